// libFuzzer target: the YAML configuration loader. Bad input must end in
// mmprint::ConfigError; a loaded configuration must survive `config show` and reload.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const mmprint::Config c = mmprint::parse_config(text, "fuzz.yaml");
    const std::string shown = mmprint::to_yaml(c);
    if (mmprint::to_yaml(mmprint::parse_config(shown, "shown.yaml")) != shown) std::abort();
  } catch (const mmprint::ConfigError&) {
  }
  return 0;
}
