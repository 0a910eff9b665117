// The bridge firmware: an Arduino Uno (ATmega328P) or Mega (ATmega2560) at 16 MHz between the
// host's USB serial line and the three MD25 boards on the I2C bus. All the protocol's logic is
// protocol::BridgeCore (protocol, the same source the host's simulator runs); this
// file is the hardware under it:
//
//   UART0   115200 baud 8N1 (U2X, UBRR 16: 117 647 baud, +2.1 %, inside the 8N1 tolerance),
//           received bytes into a ring by the RX interrupt, sent from a ring by UDRE.
//   TWI     100 kHz master; every transfer bounded in time, so a dead board cannot hang the
//           loop (the access fails and is reported instead).
//   Timer0  a 1-ms tick (CTC, /64, OCR0A 249).
//   WDT     the AVR's watchdog at 250 ms, reset every loop: a hung loop restarts the bridge,
//           which then stops every motor and tells the host why (status flag).
//   Sleep   idle mode whenever the loop has nothing to do: an interrupt wakes it.
//   Timer1  the print head's extruder, a stepper driver on STEP = PB1, DIR = PB0 (Uno D9/D8,
//           Mega D52/D53): a 20-kHz tick while steps are due. Each command's steps join
//           those still due, n, spread over the command period's P ticks as Bresenham
//           would: each tick adds n to an accumulator and steps (a 2-µs pulse) when it
//           passes P — n steps in P ticks, evenly, no division, at most one a tick. It
//           stops when none is due. DIR high pulls filament back.
//
// The link watchdog — every motor to stop when no good frame came for 200 ms — is BridgeCore's.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <stdint.h>
#include <util/twi.h>

#include "mmprint/protocol/bridge_core.hpp"

#ifndef F_CPU
#error "F_CPU must be set (16000000UL for the Uno and the Mega)"
#endif

// The Mega names its first UART's vectors with a 0.
#if defined(USART0_RX_vect)
#define BRIDGE_UART_RX USART0_RX_vect
#define BRIDGE_UART_UDRE USART0_UDRE_vect
#else
#define BRIDGE_UART_RX USART_RX_vect
#define BRIDGE_UART_UDRE USART_UDRE_vect
#endif

namespace {

using namespace mmprint::protocol;

constexpr uint8_t kMd25Address[kBoards] = {0x58, 0x59, 0x5A};  // 7-bit (0xB0, 0xB2, 0xB4)

// --- the millisecond clock
volatile uint32_t g_ms = 0;

uint32_t millis() {
  const uint8_t sreg = SREG;
  cli();
  const uint32_t ms = g_ms;
  SREG = sreg;
  return ms;
}

// --- the UART's rings (one writer, one reader each: the index updates are single bytes)
constexpr uint8_t kRing = 128;  // a power of two
volatile uint8_t g_rx[kRing], g_tx[kRing];
volatile uint8_t g_rx_head = 0, g_rx_tail = 0, g_tx_head = 0, g_tx_tail = 0;
volatile uint16_t g_rx_overruns = 0;

void uart_init() {
  UCSR0A = _BV(U2X0);  // the speed's doubling before the divisor (as the Arduino core does)
  UBRR0H = 0;
  UBRR0L = 16;
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
}

bool rx_pop(uint8_t& b) {
  if (g_rx_tail == g_rx_head) return false;
  b = g_rx[g_rx_tail];
  g_rx_tail = static_cast<uint8_t>((g_rx_tail + 1) & (kRing - 1));
  return true;
}

uint8_t tx_room() { return static_cast<uint8_t>((g_tx_tail - g_tx_head - 1) & (kRing - 1)); }

void tx_push(const uint8_t* data, uint8_t n) {
  for (uint8_t i = 0; i < n; ++i) {
    g_tx[g_tx_head] = data[i];
    g_tx_head = static_cast<uint8_t>((g_tx_head + 1) & (kRing - 1));
  }
  UCSR0B |= _BV(UDRIE0);
}

// --- the I2C bus, bounded: each wait gives up after ~1 ms
constexpr uint16_t kTwiSpins = 2000;

void twi_init() {
  TWSR = 0;                              // prescaler 1
  TWBR = ((F_CPU / 100000UL) - 16) / 2;  // 100 kHz
  TWCR = _BV(TWEN);
}

bool twi_wait() {
  for (uint16_t i = 0; i < kTwiSpins; ++i)
    if (TWCR & _BV(TWINT)) return true;
  return false;
}

bool twi_start(uint8_t address_rw) {
  TWCR = _BV(TWINT) | _BV(TWSTA) | _BV(TWEN);
  if (!twi_wait() || (TW_STATUS != TW_START && TW_STATUS != TW_REP_START)) return false;
  TWDR = address_rw;
  TWCR = _BV(TWINT) | _BV(TWEN);
  if (!twi_wait()) return false;
  return TW_STATUS == TW_MT_SLA_ACK || TW_STATUS == TW_MR_SLA_ACK;
}

bool twi_send(uint8_t b) {
  TWDR = b;
  TWCR = _BV(TWINT) | _BV(TWEN);
  return twi_wait() && TW_STATUS == TW_MT_DATA_ACK;
}

void twi_stop() { TWCR = _BV(TWINT) | _BV(TWSTO) | _BV(TWEN); }

class TwiBus : public Md25Bus {
 public:
  bool write(uint8_t board, uint8_t reg, const uint8_t* data, uint8_t n) override {
    if (board >= kBoards) return false;
    bool ok = twi_start(static_cast<uint8_t>(kMd25Address[board] << 1)) && twi_send(reg);
    for (uint8_t i = 0; ok && i < n; ++i) ok = twi_send(data[i]);
    twi_stop();
    return ok;
  }
  bool read(uint8_t board, uint8_t reg, uint8_t* data, uint8_t n) override {
    if (board >= kBoards || n == 0) return false;
    bool ok = twi_start(static_cast<uint8_t>(kMd25Address[board] << 1)) && twi_send(reg) &&
              twi_start(static_cast<uint8_t>((kMd25Address[board] << 1) | 1));
    for (uint8_t i = 0; ok && i < n; ++i) {
      const bool last = i + 1 == n;
      TWCR = static_cast<uint8_t>(_BV(TWINT) | _BV(TWEN) | (last ? 0 : _BV(TWEA)));
      ok = twi_wait() && TW_STATUS == (last ? TW_MR_DATA_NACK : TW_MR_DATA_ACK);
      if (ok) data[i] = TWDR;
    }
    twi_stop();
    return ok;
  }
};

void timer_init() {
  TCCR0A = _BV(WGM01);             // CTC
  TCCR0B = _BV(CS01) | _BV(CS00);  // /64: 250 kHz
  OCR0A = 249;                     // 1 ms
  TIMSK0 = _BV(OCIE0A);
}

TwiBus g_bus;

// --- the extruder's stepper
constexpr uint16_t kStepTick = 20000;   // [Hz] Timer1's tick: 16 MHz / 8 / 100
volatile uint16_t g_step_add = 0;       // n: the steps due when the command came (≤ P)
volatile uint16_t g_step_period = 200;  // P: the command period in ticks
volatile uint16_t g_step_accumulator = 0;
volatile int16_t g_steps_due = 0;  // still to make; the sign is the direction

void stepper_init() {
  DDRB |= _BV(PB0) | _BV(PB1);
  PORTB &= static_cast<uint8_t>(~(_BV(PB0) | _BV(PB1)));
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11);  // CTC, /8: 2 MHz
  OCR1A = 99;                       // 20 kHz
}

class StepperExtruder : public Extruder {
 public:
  void add_steps(int16_t steps, uint16_t period_ms) override {
    const uint8_t sreg = SREG;
    cli();
    int32_t due = static_cast<int32_t>(g_steps_due) + steps;
    due = due > 32767 ? 32767 : due < -32767 ? -32767 : due;
    g_steps_due = static_cast<int16_t>(due);
    const uint16_t left = static_cast<uint16_t>(due < 0 ? -due : due);
    const uint16_t ticks =
        static_cast<uint16_t>((period_ms < 1 ? 1 : period_ms) * (kStepTick / 1000));
    g_step_period = ticks;
    g_step_add = left < ticks ? left : ticks;
    if (g_step_accumulator >= ticks) g_step_accumulator = 0;
    if (due < 0) PORTB |= _BV(PB0);  // the direction before any step in it
    if (due > 0) PORTB &= static_cast<uint8_t>(~_BV(PB0));
    TIMSK1 = left ? _BV(OCIE1A) : 0;  // no tick while it stands
    SREG = sreg;
  }
  int16_t stop() override {
    const uint8_t sreg = SREG;
    cli();
    const int16_t due = g_steps_due;
    g_steps_due = 0;
    g_step_add = 0;
    TIMSK1 = 0;
    SREG = sreg;
    return due;
  }
};

StepperExtruder g_extruder;

}  // namespace

ISR(TIMER1_COMPA_vect) {
  const int16_t due = g_steps_due;
  if (due == 0) {
    TIMSK1 = 0;  // all made: the tick stops until the next command brings steps
    return;
  }
  uint16_t a = static_cast<uint16_t>(g_step_accumulator + g_step_add);
  if (a >= g_step_period) {
    a = static_cast<uint16_t>(a - g_step_period);
    PORTB |= _BV(PB1);
    __builtin_avr_delay_cycles(32);  // 2 µs high: A4988 ≥ 1 µs, DRV8825 ≥ 1.9 µs
    PORTB &= static_cast<uint8_t>(~_BV(PB1));
    g_steps_due = static_cast<int16_t>(due > 0 ? due - 1 : due + 1);
  }
  g_step_accumulator = a;
}

ISR(TIMER0_COMPA_vect) { g_ms = g_ms + 1; }

ISR(BRIDGE_UART_RX) {
  const uint8_t b = UDR0;
  const uint8_t next = static_cast<uint8_t>((g_rx_head + 1) & (kRing - 1));
  if (next == g_rx_tail) {
    g_rx_overruns = g_rx_overruns + 1;  // lost: the session resends it
    return;
  }
  g_rx[g_rx_head] = b;
  g_rx_head = next;
}

ISR(BRIDGE_UART_UDRE) {
  if (g_tx_tail == g_tx_head) {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
    return;
  }
  UDR0 = g_tx[g_tx_tail];
  g_tx_tail = static_cast<uint8_t>((g_tx_tail + 1) & (kRing - 1));
}

// Pure virtual calls cannot happen here; the symbol must exist for the vtable.
extern "C" void __cxa_pure_virtual() {
  for (;;) {
  }
}

int main() {
  // Why we (re)started: the host learns it from the status flags.
  const uint8_t cause = MCUSR;
  MCUSR = 0;
  wdt_disable();
  uint16_t reset_flags = 0;
  if (cause & (_BV(PORF) | _BV(BORF))) reset_flags |= kResetPowerOn;
  if (cause & _BV(WDRF)) reset_flags |= kResetWatchdog;
  if (reset_flags == 0) reset_flags = kResetPowerOn;  // external reset (the USB chip's DTR)

  uart_init();
  twi_init();
  stepper_init();
  set_sleep_mode(SLEEP_MODE_IDLE);  // the UART, the TWI and the timers keep running
  timer_init();
  sei();

  BridgeSetup setup;
  for (uint8_t i = 0; i < 3; ++i) setup.firmware[i] = kFirmwareVersion[i];
  static BridgeCore core(g_bus, setup, &g_extruder);
  core.start(millis(), reset_flags);
  wdt_enable(WDTO_250MS);

  uint8_t frame[kMaxFrame];
  uint32_t last = 0;
  bool blocked = true;  // a frame may be waiting for room in the UART's ring
  for (;;) {
    wdt_reset();
    const uint32_t now = millis();
    bool arrived = false;
    for (uint8_t b; rx_pop(b);) {
      core.receive(b, now);
      arrived = true;
    }
    // The extruder's tick wakes the loop 20 000 times a second: it works only when a byte
    // came, the millisecond changed, or a frame waits for room.
    if (arrived || now != last || blocked) {
      last = now;
      core.tick(now);
      blocked = false;
      for (;;) {
        if (tx_room() < kMaxFrame) {
          blocked = true;
          break;
        }
        const uint8_t n = core.transmit(frame, now);
        if (n == 0) break;
        tx_push(frame, n);
      }
    }
    // Nothing came: sleep until the next interrupt — a byte in, room in the UART, or the
    // millisecond tick — so that the loop's load shows as the time it is awake. Interrupts
    // are enabled by the instruction before `sleep`, so a byte arriving in between wakes it.
    cli();
    if (g_rx_tail == g_rx_head) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }
}
