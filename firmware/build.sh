#!/bin/bash
# firmware/build.sh OUT_DIR [AVR_GXX]: builds the bridge firmware for the Arduino Uno
# (ATmega328P) and Mega (ATmega2560) with Debian's gcc-avr — firmware/src and the protocol's
# own sources (protocol), every warning an error — and checks that it fits: flash
# below the board's minus its bootloader (Optiboot 512 B, the Mega's 8 KB), static RAM leaving
# at least 512 B for the stack. Prints flash and RAM use; with QUOTED=FILE in the environment,
# also fails when FILE's quote of the Uno's figures ("(N B) of 31.5 KB flash, M B of 2 KB static
# RAM", firmware/README.md) is more than 1 % from what was built.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
out=${1:?usage: build.sh OUT_DIR [AVR_GXX]}
gxx=${2:-avr-g++}
if ! command -v "$gxx" >/dev/null || ! command -v avr-objcopy >/dev/null; then
  echo "avr-g++/avr-objcopy not found: the bridge's toolchain is Debian's gcc-avr, binutils-avr and avr-libc (scripts/setup.sh installs them)" >&2
  exit 1
fi
mkdir -p "$out"
# Whether $1 is more than 1 % away from $2.
off() { [ $((100 * ($1 - $2))) -gt "$2" ] || [ $((100 * ($2 - $1))) -gt "$2" ]; }
status=0
for spec in atmega328p:32256:2048 atmega2560:253952:8192; do
  IFS=: read -r mcu flash_max ram <<< "$spec"
  elf=$out/bridge_$mcu.elf
  "$gxx" -std=c++14 -Os -mmcu="$mcu" -DF_CPU=16000000UL -fno-exceptions -fno-rtti \
    -fno-threadsafe-statics -ffunction-sections -fdata-sections -Wl,--gc-sections \
    -Wall -Wextra -Werror -I"$root/protocol/include" \
    "$here/src/main.cpp" "$root"/protocol/src/*.cpp -o "$elf"
  avr-objcopy -O ihex -R .eeprom "$elf" "$out/bridge_$mcu.hex"
  read -r text data bss _ < <(avr-size "$elf" | tail -1)
  flash=$((text + data)) static_ram=$((data + bss))
  printf '%s: flash %d B of %d (%d %%), static RAM %d B of %d (%d B left for the stack)\n' \
    "$mcu" "$flash" "$flash_max" $((100 * flash / flash_max)) "$static_ram" "$ram" $((ram - static_ram))
  if [ "$flash" -gt "$flash_max" ] || [ $((ram - static_ram)) -lt 512 ]; then
    echo "$mcu: does not fit" >&2
    status=1
  fi
  if [ "$mcu" = atmega328p ] && [ -n "${QUOTED:-}" ]; then
    quote=$(grep -Eo '\([0-9 ]+ B\) of 31.5 KB flash, [0-9 ]+ B of 2 KB static RAM' "$QUOTED" | head -n 1 | tr -d ' ')
    q_flash=$(sed -E 's/^\(([0-9]+)B\).*/\1/' <<< "$quote")
    q_ram=$(sed -E 's/.*flash,([0-9]+)Bof2KB.*/\1/' <<< "$quote")
    if [ -z "$quote" ]; then
      echo "$QUOTED quotes no flash and RAM figures of the $mcu" >&2
      status=1
    elif off "$flash" "$q_flash" || off "$static_ram" "$q_ram"; then
      echo "$QUOTED quotes $q_flash B of flash and $q_ram B of static RAM for the $mcu; it built to $flash and $static_ram" >&2
      status=1
    fi
  fi
done
exit $status
