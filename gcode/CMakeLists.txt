mmprint_library(gcode
  src/interpreter.cpp
  src/lexer.cpp
  src/line_reader.cpp
  src/reader.cpp
  PUBLIC mmprint::core
  PRIVATE fmt::fmt)
