add_library(mmprint_gcode
  src/interpreter.cpp
  src/lexer.cpp
  src/line_reader.cpp
  src/reader.cpp)
add_library(mmprint::gcode ALIAS mmprint_gcode)
target_include_directories(mmprint_gcode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mmprint_gcode PUBLIC mmprint::core PRIVATE fmt::fmt)
mmprint_warnings(mmprint_gcode)
