// The host's own speed, measured beside a benchmark: a fixed single-threaded job (libm's sincos
// over a sweep of angles, a million calls). The project's machine is a shared virtual one whose
// speed comes and goes by half within minutes (about 11 ms a job in its fast phase, 14 … 20 ms
// in its slow ones), so a rate alone measures the phase as much as the code; a design target is
// therefore a ratio to this job, timed in the same run (check_targets.py
// NAME:faster_than:BM_HostReference>=R) or, closer still, between the benchmark's own
// iterations (a counter of the benchmark, e.g. bench_gcode's lines/reference).
#pragma once

#include <benchmark/benchmark.h>

namespace mmprint::bench {

// Runs the job once; its wall time [s].
double host_reference_job();

// The job as a benchmark; a benchmark program registers it as BM_HostReference (MinTime 0.5 s).
// Counter ns/sincos.
void host_reference(benchmark::State& state);

}  // namespace mmprint::bench
