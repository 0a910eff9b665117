// `mmprint print FILE (--sim | --port DEV)`: the job planned and printed by the runtime's
// closed loop on the simulated robot or a bridge; then how it went.
#include <fmt/format.h>

#include <optional>

#include "console.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/progress.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/runtime/diagnostics.hpp"
#include "mmprint/runtime/job_bounds.hpp"
#include "mmprint/runtime/joint_plan.hpp"
#include "mmprint/runtime/print.hpp"
#include "mmprint/runtime/resume.hpp"

namespace mmprint::host {

namespace {

int usage(const std::string& message) {
  fmt::print(stderr, "mmprint print: error: {}\n", message);
  return kExitUsage;
}

// The options that cannot go together, in words ("" when they can).
std::string conflict(const PrintOptions& o) {
  if (o.sim == !o.port.empty())
    return o.sim ? "--sim and --port: the built-in simulator or a bridge, not both"
                 : "where to print: --port DEV (a bridge, or the link `mmprint sim --pty-link` "
                   "made), or --sim (the built-in simulator)";
  if (!o.sim && (o.fast || !o.truth_log.empty() || !o.firmware.empty()))
    return fmt::format(
        "{} goes with --sim (a real robot runs in real time, and its truth is the "
        "simulator's: mmprint sim --truth-log)",
        o.fast                 ? "--fast"
        : !o.truth_log.empty() ? "--truth-log"
                               : "--firmware");
  if ((o.resume || o.from_line > 0) && (o.file == "-" || runtime::is_joint_plan_file(o.file)))
    return "--resume and --from-line go on with a G-code file read twice: not a pipe, not a joint "
           "plan";
  if (o.resume && o.from_line > 0) return "--resume or --from-line: one place to go on from";
  return {};
}

runtime::MachineOptions machine_options(const PrintOptions& o) {
  runtime::MachineOptions m;
  m.port = o.port;
  m.fast = o.fast;
  m.firmware = o.firmware;
  // Real time: the simulator behind a pseudo-terminal, the host on its serial stack — the demo
  // runs what a real bridge would. --fast: the simulator in process behind the same device
  // seam, 6× faster than through the pty's two hops a period (measured: 465× against 74× real
  // time). The firmware's image can only be reached through the line.
  m.kind = !o.sim                             ? runtime::MachineOptions::Kind::port
           : (!o.fast || !o.firmware.empty()) ? runtime::MachineOptions::Kind::simulated_link
                                              : runtime::MachineOptions::Kind::simulated;
  return m;
}

void print_report(const std::string& name, const PrintOptions& o, const runtime::Machine& machine,
                  const runtime::PrintReport& r, bool joints) {
  const auto row = [](const char* key, const std::string& value) {
    fmt::print("  {:<15} {}\n", key, value);
  };
  fmt::print("{} on {}{}\n", name, machine.name(),
             o.method == "thesis" ? " (the thesis' method)" : "");
  row("duration",
      o.sim ? fmt::format("{} simulated in {:.1f} s ({:.{}f}× real time)",
                          format_duration(r.duration), r.wall, r.duration / std::max(r.wall, 1e-9),
                          r.duration < 10 * r.wall ? 1 : 0)
            : format_duration(r.duration));
  row(joints ? "nozzle" : "while extruding",
      fmt::format("rms {:.3f} mm, p95 {}{:.3f} mm, max {:.3f} mm over {} periods ({} nozzle "
                  "against the plan)",
                  units::m_to_mm(r.rms), r.p95_exact ? "" : "≈ ", units::m_to_mm(r.p95),
                  units::m_to_mm(r.max), format_count(r.samples), r.truth ? "true" : "measured"));
  if (r.beta_clamped > 0)
    row("beta", fmt::format("{} bytes clamped to 0..255", format_count(r.beta_clamped)));
  for (const auto& [label, text] : r.machine) row(label.c_str(), text);
  // The estimate against the truth only where there is one (--sim): a robot on a port, real
  // or `mmprint sim`'s, has none to show.
  const std::string against =
      r.truth ? fmt::format(
                    "the estimate within {:.3f} mm RMS of the true platform ({:.3f} mm "
                    "at worst)",
                    units::m_to_mm(r.pose_rms), units::m_to_mm(r.pose_max))
              : std::string();
  if (!r.vision.empty()) {
    row("cameras", r.vision);
    // Re-localised: the cameras agreed with each other against the estimate for
    // control.odometry.relocalise_after; inconsistent: refused poses that disagreed with each
    // other too (a camera to look at, if there are many).
    const std::string recovered =
        r.vision_relocalised > 0
            ? fmt::format(", re-localised {} time{} (refused at most {:.1f} s)",
                          r.vision_relocalised, r.vision_relocalised == 1 ? "" : "s",
                          r.vision_longest_refused)
            : std::string();
    const std::string erratic = r.vision_inconsistent > 0
                                    ? fmt::format(", {} refused disagreeing with the one before",
                                                  format_count(r.vision_inconsistent))
                                    : std::string();
    std::string gaps;  // odometry alone: the cameras blacked out, or out of the map
    for (std::size_t i = 0; i < r.vision_gaps.size(); ++i) {
      const auto [from, to] = r.vision_gaps[i];
      if (i < 3)
        gaps += fmt::format("{} {:.1f} s from {:.1f} s", i ? "," : "; none for", to - from, from);
    }
    if (r.vision_gaps.size() > 3) gaps += fmt::format(" and {} more", r.vision_gaps.size() - 3);
    row("fusion",
        fmt::format(
            "{} poses fused, {} refused by the gate{}{}{}{}", format_count(r.vision_applied),
            format_count(r.vision_gated), recovered, erratic, gaps,
            r.truth ? fmt::format("; {}, heading {:.2f} mrad RMS", against, r.heading_rms * 1e3)
                    : std::string()));
  } else if (r.truth && r.pose_rms > 0) {
    row("platform", "odometry alone: " + against);
  }
}

}  // namespace

int run_print(const PrintOptions& o, const runtime::Cameras& cameras) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  if (const std::string why = conflict(o); !why.empty()) return usage(why);
  // The cameras: on the simulator, its own (rendered from the true pose); a real robot's, its
  // configured sources through cv::VideoCapture (none named: odometry alone; `mmprint sim`'s
  // streams are named in examples/robots/sim-cameras.yaml) — both in mmprint-vision.
  const bool cameras_wanted =
      config.vision.enabled && !o.no_vision &&
      (o.sim || !config.vision.left.source.empty() || !config.vision.right.source.empty());
  if (cameras_wanted && !(o.sim ? bool(cameras.simulated) : bool(cameras.captured)))
    return run_with_cameras();

  runtime::DiagnosticLog log;
  gcode::Options options;
  options.on_diagnostic = [&log](const gcode::Diagnostic& d) { log.add(d); };
  const bool joints = runtime::is_joint_plan_file(o.file);
  runtime::PrintOptions run;
  run.thesis_method = o.method == "thesis";
  run.every_period = joints;
  run.truth_log = o.truth_log;
  run.log = o.log;
  run.inputs = {o.file, o.config, o.firmware};
  std::string name = o.file;
  runtime::PrintReport r;
  std::unique_ptr<runtime::Machine> machine;
  try {
    // The file first (a bad one fails before the robot is touched), then the robot.
    std::optional<gcode::Reader> reader;
    std::unique_ptr<runtime::Plan> plan;
    if (joints) {  // a joint-space plan (the thesis' experiment): no G-code, no extrusion
      plan = std::make_unique<runtime::JointPlan>(runtime::load_joint_plan(o.file, config), config);
    } else {
      // The whole file read once through the planner: a bad line, or a job longer than
      // gcode.max_job_duration, is refused before anything moves.
      runtime::size_job(o.file, config);
      reader.emplace(open_source(o.file), o.file == "-" ? "<stdin>" : o.file, config, options);
      name = reader->name();
      auto gcode = std::make_unique<runtime::GcodePlan>(*reader, config, run.thesis_method);
      if (o.resume || o.from_line > 0)
        gcode->resume_from(
            o.resume ? runtime::read_resume(
                           o.resume_state.empty() ? runtime::resume_path(o.file) : o.resume_state,
                           o.file)
                     : runtime::ResumePoint{o.from_line, false},
            config.print.pause_lift, config.print.pause_retract);
      plan = std::move(gcode);
    }
    // The simulated robot stands where the plan starts; a real one where it is.
    const Config start = o.sim ? runtime::starting_at(config, plan->start()) : config;
    if (cameras_wanted) run.cameras = runtime::print_cameras(cameras, start, o.sim, o.fast);
    TerminalKeys keys(!o.quiet && o.file != "-");
    const runtime::Operator op = terminal_operator(&keys);
    machine = runtime::make_machine(start, machine_options(o), op);
    if (!o.sim && !o.quiet && !machine->bridge().empty())
      fmt::print(stderr, "{}: {}\n", o.port, machine->bridge());
    Progress progress(o.sim ? (o.fast ? "print (simulated, fast)" : "print (simulated)") : "print",
                      plan->size(), !o.quiet && stderr_is_terminal() && !joints);
    r = runtime::print(*plan, *machine, start, run, op, [&](const runtime::PrintProgress& p) {
      if (!progress.enabled()) return;
      progress.update_now(p.bytes_read,
                          fmt::format("line {}, layer {}{}", format_count(p.line), p.layer,
                                      !p.fault.empty() ? "  PAUSED on a fault (p resumes)"
                                      : p.paused       ? "  PAUSED (p resumes)"
                                      : p.pausing      ? "  pausing..."
                                                       : ""));
    });
    progress.clear();
  } catch (const DeviceError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitDevice;
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  for (const std::string& w : log.warning_lines()) fmt::print(stderr, "{}\n", w);
  print_report(name, o, *machine, r, joints);
  if (r.stopped && !r.bad_input && !joints && o.file != "-") try {  // where to go on from
      runtime::write_resume(runtime::resume_path(o.file), o.file, *r.stopped);
      fmt::print(stderr, "{}: to go on from line {} (layer {}): mmprint print {} --resume\n", name,
                 r.stopped->line, r.stopped->layer, o.file);
    } catch (const Error& e) {
      fmt::print(stderr, "{}\n", e.what());
    }
  if (r.bad_input) {  // the file's own message names its place
    fmt::print(stderr, "{}\n{}: stopped after line {}; all motors stopped (β = 128)\n", r.failure,
               name, r.last_line);
    return kExitInput;
  }
  if (r.fault) {  // paused by itself, lifted and retracted, with nobody to resume it
    fmt::print(stderr,
               "{}: print fault: {}: stopped after line {}, the nozzle lifted and the filament "
               "retracted; all motors stopped (β = 128)\n",
               name, r.failure, r.last_line);
    return kExitFault;
  }
  if (!r.failure.empty()) {
    fmt::print(stderr, "{}: {}: stopped after line {}; all motors stopped (β = 128)\n", name,
               r.failure, r.last_line);
    return kExitDevice;
  }
  if (r.interrupted) {
    fmt::print(stderr, "{}: interrupted: stopped after line {}; all motors stopped (β = 128)\n",
               name, r.last_line);
    return kExitInterrupted;
  }
  fmt::print("  {:<15} line {}, {:.3f} mm from the planned end\n", "ended", r.last_line,
             units::m_to_mm(r.final_error));
  // Under --sim the true nozzle is there to judge a G-code print by: outside print.tolerance
  // it is a print fault, as a part out of tolerance is scrap however smoothly it ran.
  if (r.truth && !joints && r.samples > 0) {
    const double rms = units::m_to_mm(r.rms), max = units::m_to_mm(r.max);
    const double rms_tol = units::m_to_mm(config.print.tolerance_rms),
                 max_tol = units::m_to_mm(config.print.tolerance_max);
    if (r.rms <= config.print.tolerance_rms && r.max <= config.print.tolerance_max) {
      fmt::print(
          "  {:<15} within tolerance: rms {:.3f} ≤ {:.3f} mm, max {:.3f} ≤ {:.3f} mm "
          "(print.tolerance)\n",
          "verdict", rms, rms_tol, max, max_tol);
      return kExitOk;
    }
    const std::string missed =
        r.rms > config.print.tolerance_rms && r.max > config.print.tolerance_max
            ? fmt::format("rms {:.3f} > {:.3f} mm and max {:.3f} > {:.3f} mm", rms, rms_tol, max,
                          max_tol)
        : r.rms > config.print.tolerance_rms ? fmt::format("rms {:.3f} > {:.3f} mm", rms, rms_tol)
                                             : fmt::format("max {:.3f} > {:.3f} mm", max, max_tol);
    fmt::print("  {:<15} OUTSIDE TOLERANCE: {} (print.tolerance)\n", "verdict", missed);
    fmt::print(stderr,
               "{}: print fault: the true nozzle missed print.tolerance while extruding: {}\n",
               name, missed);
    return kExitFault;
  }
  return kExitOk;
}

}  // namespace mmprint::host
