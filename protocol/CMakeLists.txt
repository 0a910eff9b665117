# The wire protocol between host and bridge (issue 6): frames and messages, shared with the
# firmware — no heap, no exceptions, C++14, nothing beyond <stdint.h>, so avr-gcc builds the
# same sources (firmware/).
mmprint_library(protocol
  src/frame_codec.cpp
  src/messages.cpp
  src/session.cpp
  src/bridge_core.cpp)

