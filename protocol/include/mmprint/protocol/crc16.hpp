// CRC-16/CCITT-FALSE — in the RevEng catalogue CRC-16/IBM-3740: width 16, polynomial 0x1021,
// initial value 0xFFFF, neither input nor output reflected, no final XOR. Its published check
// value, the CRC of the nine ASCII bytes "123456789", is 0x29B1 (tests/test_protocol.cpp).
//
// Shared with the bridge firmware: C++14, no library beyond <stdint.h> and <stddef.h>, no
// table (an AVR's 2 KB of RAM are dearer than the ~100 cycles a byte of the bitwise form).
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace mmprint {
namespace protocol {

constexpr uint16_t kCrcInit = 0xFFFF;

// The CRC after one more byte.
inline uint16_t crc16_update(uint16_t crc, uint8_t byte) {
  crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(byte) << 8));
  for (int bit = 0; bit < 8; ++bit)
    crc = static_cast<uint16_t>((crc & 0x8000u) ? (crc << 1) ^ 0x1021u : crc << 1);
  return crc;
}

// The CRC of `n` bytes.
inline uint16_t crc16(const uint8_t* data, size_t n) {
  uint16_t crc = kCrcInit;
  for (size_t i = 0; i < n; ++i) crc = crc16_update(crc, data[i]);
  return crc;
}

}  // namespace protocol
}  // namespace mmprint
