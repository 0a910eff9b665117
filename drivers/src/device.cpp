#include "mmprint/drivers/device.hpp"

namespace mmprint::drivers {
static_assert(kMotors == 5, "the bridge drives five motors");
}  // namespace mmprint::drivers
