#!/bin/bash
# avr_build_check.sh AVR_GXX SOURCE_DIR OUT_DIR: compiles the protocol codec for both bridge
# MCUs with the firmware's flags; prints each object's flash and RAM use.
set -euo pipefail
gxx=$1 src=$2 out=$3
if [ -z "$gxx" ] || [ "$gxx" = "MMPRINT_AVR_GXX-NOTFOUND" ] || ! command -v "$gxx" >/dev/null; then
  echo "avr-g++ not found: the bridge's toolchain is Debian's gcc-avr and avr-libc (scripts/setup.sh installs them)" >&2
  exit 1
fi
mkdir -p "$out"
for mcu in atmega328p atmega2560; do
  for f in frame_codec messages session bridge_core; do
    "$gxx" -std=c++14 -mmcu=$mcu -Os -Wall -Wextra -Werror -fno-exceptions -fno-rtti \
      -I"$src/include" -c "$src/src/$f.cpp" -o "$out/$f.$mcu.o"
  done
  avr-size "$out"/*.$mcu.o | sed "s/^/$mcu: /"
done
