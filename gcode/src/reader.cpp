#include "mmprint/gcode/reader.hpp"

#include "mmprint/core/error.hpp"

namespace mmprint::gcode {

Reader::Reader(std::unique_ptr<ByteSource> source, std::string name, const Config& config,
               Options options)
    : lines_(std::move(source), name), interp_(config, name, std::move(options)) {}

const Item* Reader::next() {
  for (;;) {
    if (const Item* it = interp_.next()) return it;
    if (done_) return nullptr;
    if (interp_.halted() || interp_.program_ended()) {
      done_ = true;
      continue;
    }
    const std::optional<Line> line = lines_.next();
    if (!line) {
      done_ = true;
      interp_.finish(last_line_);
      continue;
    }
    last_line_ = line->number;
    if (!lex_line(line->text, block_, lex_error_, &is_opaque)) {
      std::string msg = std::move(lex_error_.message);
      if (!line->terminated) msg = "the file ends in the middle of a line (truncated?): " + msg;
      throw InputError({lines_.name(), line->number, lex_error_.column}, msg);
    }
    if (line->terminated) {
      interp_.execute(block_, line->number);
    } else {
      try {
        interp_.execute(block_, line->number);
      } catch (const InputError& e) {
        throw InputError(e.where(),
                         "the file ends in the middle of a line (truncated?): " + e.message());
      }
      interp_.warn_at(line->number, static_cast<std::uint32_t>(line->text.size() + 1),
                      "the file does not end with a newline: it may be truncated",
                      "no final newline");
    }
  }
}

}  // namespace mmprint::gcode
