// libFuzzer target: the whole G-code front end (line reader, lexer, interpreter, arcs) on
// arbitrary bytes. Bad input must end in mmprint::InputError; anything else (a crash, a
// sanitizer report, another exception, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/gcode/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const mmprint::Config config = [] {
    mmprint::Config c = mmprint::default_config();
    c.gcode.extruders = 2;
    c.gcode.retraction.zlift = 0.2e-3;
    return c;
  }();
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const bool strict : {false, true}) {
    mmprint::gcode::Options options;
    options.strict = strict;
    std::size_t diagnostics = 0;
    options.on_diagnostic = [&](const mmprint::gcode::Diagnostic&) { ++diagnostics; };
    try {
      mmprint::gcode::Reader reader(mmprint::memory_source(bytes), "fuzz.gcode", config,
                                    options);
      double e = 0;
      while (const mmprint::gcode::Item* item = reader.next()) {
        if (item->type == mmprint::gcode::Item::Type::move) {
          // Invariants of every move: finite, continuous filament count.
          const mmprint::Move& m = item->move;
          if (!m.end.allFinite() || !m.start.allFinite() || !(m.feed > 0) ||
              std::abs(m.e - (e + m.de)) > 1e-9 * (1 + std::abs(m.e)))
            std::abort();
          e = m.e;
        }
      }
    } catch (const mmprint::InputError&) {
    }
  }
  return 0;
}
