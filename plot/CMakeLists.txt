# The pictures of `mmprint plot`, and mmprint-plot, the one executable that links them: mmprint
# hands over to it (host/src/plot_launcher.cpp), so that no other command loads the drawing.
# cairo draws both formats (its image surface written as PNG, its SVG surface) and sets the
# text in a real font through fontconfig.
# What mmprint reads from its command line and hands over (options/): headers alone, which
# mmprint links without the drawing.
add_library(mmprint_plot_options INTERFACE)
add_library(mmprint::plot_options ALIAS mmprint_plot_options)
target_include_directories(mmprint_plot_options INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/options/include)

find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mmprint_library(plot
  src/canvas.cpp
  src/console.cpp
  src/kit.cpp
  src/plot.cpp
  src/print_figure.cpp
  src/trajectory_figure.cpp
  PUBLIC mmprint::core mmprint::plot_options
  PRIVATE fmt::fmt PkgConfig::CAIRO)

add_executable(mmprint-plot main.cpp)
target_link_libraries(mmprint-plot PRIVATE mmprint::plot fmt::fmt)
set_target_properties(mmprint-plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
mmprint_warnings(mmprint-plot)
