mmprint_library(gcode
  src/interpreter.cpp
  src/lexer.cpp
  src/reader.cpp
  PUBLIC mmprint::core
  PRIVATE fmt::fmt)
