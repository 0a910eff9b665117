#include "mmprint/core/stop.hpp"

#include <csignal>

namespace mmprint {

namespace {
volatile std::sig_atomic_t g_stop = 0;
}  // namespace

void request_stop() noexcept { g_stop = 1; }
bool stop_requested() noexcept { return g_stop != 0; }
void clear_stop_request() noexcept { g_stop = 0; }

}  // namespace mmprint
