# The bridge firmware, built with the project when Debian's gcc-avr is there:
# build/firmware/bridge_atmega328p.elf (and .hex), bridge_atmega2560.elf — what
# `mmprint sim --firmware` runs in the emulated AVR and what avrdude flashes.
find_program(MMPRINT_AVR_GXX avr-g++)
if(NOT MMPRINT_AVR_GXX)
  message(STATUS "avr-g++ not found (Debian: gcc-avr avr-libc binutils-avr): the firmware is not built")
  return()
endif()
set(MMPRINT_FIRMWARE_DIR ${CMAKE_BINARY_DIR}/firmware CACHE INTERNAL "")
file(GLOB _protocol_sources ${PROJECT_SOURCE_DIR}/drivers/protocol/src/*.cpp
     ${PROJECT_SOURCE_DIR}/drivers/protocol/include/mmprint/protocol/*.hpp)
add_custom_command(
  OUTPUT ${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf ${MMPRINT_FIRMWARE_DIR}/bridge_atmega2560.elf
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build.sh ${MMPRINT_FIRMWARE_DIR} ${MMPRINT_AVR_GXX}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build.sh ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp
          ${_protocol_sources}
  COMMENT "Building the bridge firmware (ATmega328P, ATmega2560)"
  VERBATIM)
add_custom_target(firmware ALL DEPENDS ${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf)
