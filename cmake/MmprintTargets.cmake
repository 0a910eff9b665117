# Warnings for the project's own targets (not for third-party code).
function(mmprint_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
endfunction()

# mmprint_library(NAME src... PUBLIC deps... PRIVATE deps...): one folder's library, with its
# include/ directory, the mmprint::NAME alias and the project's warnings.
function(mmprint_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  add_library(mmprint_${name} ${ARG_UNPARSED_ARGUMENTS})
  add_library(mmprint::${name} ALIAS mmprint_${name})
  target_include_directories(mmprint_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(mmprint_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  mmprint_warnings(mmprint_${name})
endfunction()

# mmprint_config_section(LIB): LIB's config/ folder — its sections of the configuration, in
# headers with no code to link — as mmprint::LIB_config, which core builds its Config from.
function(mmprint_config_section lib)
  add_library(mmprint_${lib}_config INTERFACE)
  add_library(mmprint::${lib}_config ALIAS mmprint_${lib}_config)
  target_include_directories(mmprint_${lib}_config INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(mmprint_${lib}_config INTERFACE Eigen3::Eigen)
endfunction()
