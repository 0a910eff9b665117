# The bridge firmware, built with the project: build/firmware/bridge_atmega328p.elf (and .hex),
# bridge_atmega2560.elf — what `mmprint sim --firmware` runs in the emulated AVR and what
# avrdude flashes. Required, as its tests are: a missing toolchain stops the configuration.
find_program(MMPRINT_AVR_GXX avr-g++)
find_file(MMPRINT_AVR_IO_H avr/io.h PATHS /usr/lib/avr/include NO_DEFAULT_PATH)
if(NOT MMPRINT_AVR_GXX OR NOT MMPRINT_AVR_IO_H)
  message(FATAL_ERROR "the AVR toolchain is missing: install Debian's gcc-avr, avr-libc and "
                      "binutils-avr (scripts/setup.sh installs every package mmprint needs)")
endif()
set(MMPRINT_FIRMWARE_DIR ${CMAKE_BINARY_DIR}/firmware CACHE INTERNAL "")
file(GLOB _protocol_sources ${PROJECT_SOURCE_DIR}/protocol/src/*.cpp
     ${PROJECT_SOURCE_DIR}/protocol/include/mmprint/protocol/*.hpp)
add_custom_command(
  OUTPUT ${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf ${MMPRINT_FIRMWARE_DIR}/bridge_atmega2560.elf
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build.sh ${MMPRINT_FIRMWARE_DIR} ${MMPRINT_AVR_GXX}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build.sh ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp
          ${_protocol_sources}
  COMMENT "Building the bridge firmware (ATmega328P, ATmega2560)"
  VERBATIM)
add_custom_target(firmware ALL DEPENDS ${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf)
