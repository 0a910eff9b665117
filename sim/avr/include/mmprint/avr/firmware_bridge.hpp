// The bridge firmware's own image (firmware/, an ELF built by avr-g++) running in an emulated
// AVR (simavr, Debian's libsimavr-dev) as the simulator's bridge: its UART is the host's line,
// its TWI bus carries three emulated MD25 boards — the simulated robot's own register models
// (sim::Md25), so the firmware drives the same plant the in-process bridge does.
//
//   line → UART   the host's bytes enter the AVR's receiver at the line's pace (115200 baud
//                 8N1: one byte per 86.8 µs), as the USB chip hands them on
//   UART → line   each byte the firmware writes to UDR0 goes to the host
//   TWI           7-bit addresses 0x58, 0x59, 0x5A (0xB0, 0xB2, 0xB4): the first byte written
//                 selects the register, later bytes write or read from there on (the MD25's
//                 auto-increment); any other address is not acknowledged
//
// Time is the AVR's: 16 000 cycles a millisecond; the robot advances a millisecond after each
// one. Emulated, the AVR's sleep costs nothing, so a firmware that sleeps while idle runs
// faster than real time; its awake cycles are its load, measured here.
//
// Measured per `set_beta` (figures()): the turnaround — from the frame's last byte received to
// the first byte of its `encoders` answer sent — in the AVR's own cycles, and the I2C traffic
// it caused (bytes on the bus). simavr's TWI takes 9 TWI clock periods a byte, as the real
// bus; what a real 100-kHz bus adds beyond that (clock stretching, the MD25's own delay) it
// does not model.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mmprint/sim/simulated_bridge.hpp"

namespace mmprint::avr {

struct FirmwareFigures {
  std::string mcu;                 // "atmega328p", "atmega2560"
  std::uint64_t cycles = 0;        // the AVR's clock cycles since the start
  std::uint64_t awake_cycles = 0;  // … of them not asleep
  std::uint64_t commands = 0;      // `set_beta` frames the firmware answered
  std::uint64_t bus_bytes = 0;     // I2C bytes (addresses included) since the start
  std::uint64_t resets = 0;        // the AVR restarted: reset line or its own watchdog
  // The turnaround of each answered set_beta [µs]: a histogram, 1 µs wide bins (the last
  // bin holds everything longer).
  std::vector<std::uint32_t> turnaround_us;
  // The turnaround's percentile p (0 … 1) [µs]; 0 if none was measured.
  double turnaround(double p) const;
  double load() const { return cycles ? double(awake_cycles) / double(cycles) : 0.0; }
};

class FirmwareBridge : public sim::SimulatedBridge {
 public:
  static constexpr std::uint32_t kClock = 16'000'000;  // [Hz] the Uno's and the Mega's crystal

  // Loads the image; the MCU comes from the ELF (its .mmcu section, or its AVR architecture:
  // avr5 → ATmega328P, avr6 → ATmega2560). Throws DeviceError naming the file when it cannot.
  FirmwareBridge(const Config& config, const std::string& elf);
  ~FirmwareBridge() override;

  std::string activity() const override;
  std::string summary() const override;
  const FirmwareFigures& figures() const;
  // What the emulator said last (its log), for a report when something went wrong.
  std::string last_log() const;

 private:
  void run_ms(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) override;
  void restart() override;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mmprint::avr
