#include "mmprint/avr/firmware_bridge.hpp"

#include <avr_ioport.h>
#include <avr_uart.h>
#include <fmt/format.h>
#include <sim_avr.h>
#include <sim_cycle_timers.h>
#include <sim_elf.h>
#include <sim_irq.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <optional>

#include "mmprint/core/error.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/protocol/frame_codec.hpp"
#include "mmprint/protocol/messages.hpp"

namespace mmprint::avr {

namespace {

constexpr std::uint64_t kCyclesPerMs = FirmwareBridge::kClock / 1000;
// One byte on the line at 115200 baud 8N1 (start, 8 data, stop): 86.8 µs.
constexpr std::uint64_t kCyclesPerByte = FirmwareBridge::kClock * 10 / 115200;
constexpr std::uint8_t kFirstAddress = 0x58;     // 7-bit: the MD25 at 0xB0
constexpr std::size_t kTurnaroundBins = 20'000;  // [µs]
// The TWI's registers (the same addresses on the ATmega328P and the ATmega2560) and statuses.
constexpr std::uint16_t kTwbr = 0xB8, kTwsr = 0xB9, kTwcr = 0xBC;
constexpr std::uint16_t kTwdr = 0xBB;
constexpr std::uint8_t kTwint = 0x80, kTwea = 0x40, kTwsta = 0x20, kTwsto = 0x10, kTwen = 0x04;
constexpr std::uint8_t kTwiStart = 0x08, kTwiRepeatedStart = 0x10, kTwiNoState = 0xF8;

// simavr logs through one global function: the messages go to the bridge whose AVR said them
// (kept for reports), never to the terminal.
std::mutex g_log_mutex;
std::vector<std::pair<const avr_t*, std::string*>> g_logs;

void log_to_bridge(avr_t* avr, const int level, const char* format, va_list ap) {
  if (level > LOG_WARNING) return;  // traces: not formatted at all
  char text[256];
  std::vsnprintf(text, sizeof text, format, ap);
  const std::lock_guard<std::mutex> lock(g_log_mutex);
  for (auto& [who, log] : g_logs)
    if (who == avr || avr == nullptr) {
      *log += text;
      if (log->size() > 4096) log->erase(0, log->size() - 4096);
    }
}

// The emulator's idle: nothing to wait for (time is the simulation's, not the wall clock's).
void no_sleep(avr_t*, avr_cycle_count_t) {}

// The MCU an ELF is for, from its AVR architecture (the low 7 bits of e_flags).
std::string mcu_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char h[52] = {};
  if (!f.read(reinterpret_cast<char*>(h), sizeof h) || std::memcmp(h, "\177ELF", 4) != 0)
    throw DeviceError(path, "not an ELF file: give the firmware's .elf (firmware/build.sh)");
  const unsigned machine = h[18] | (h[19] << 8);
  if (h[4] != 1 || machine != 83)
    throw DeviceError(path, "not an AVR image: give the bridge firmware built by avr-g++");
  const unsigned flags = h[36] | (h[37] << 8);
  switch (flags & 0x7f) {
    case 5:
      return "atmega328p";
    case 6:
      return "atmega2560";
    default:
      throw DeviceError(path, fmt::format("an image for AVR architecture avr{}: the bridge runs "
                                          "on the ATmega328P (avr5) or ATmega2560 (avr6)",
                                          flags & 0x7f));
  }
}

}  // namespace

double FirmwareFigures::turnaround(double p) const {
  std::uint64_t total = 0;
  for (const std::uint32_t n : turnaround_us) total += n;
  if (total == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(total)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < turnaround_us.size(); ++i) {
    seen += turnaround_us[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return static_cast<double>(i);
  }
  return static_cast<double>(turnaround_us.size() - 1);
}

struct FirmwareBridge::Impl {
  Impl(FirmwareBridge& o, const std::string& path) : owner(o), elf(path) {}
  ~Impl() {
    {
      const std::lock_guard<std::mutex> lock(g_log_mutex);
      std::erase_if(g_logs, [this](const auto& e) { return e.second == &log; });
    }
    if (avr) {
      avr_terminate(avr);
      std::free(avr);
    }
    // What elf_read_firmware allocated is the caller's. (simavr 1.6 never frees its IRQs'
    // names and hooks: scripts/lsan.supp names those three functions for the leak check.)
    std::free(firmware.flash);
    std::free(firmware.eeprom);
    std::free(firmware.fuse);
    std::free(firmware.lockbits);
    for (std::uint32_t i = 0; i < firmware.symbolcount; ++i) std::free(firmware.symbol[i]);
    std::free(firmware.symbol);
  }

  void load() {
    {
      const std::lock_guard<std::mutex> lock(g_log_mutex);
      g_logs.emplace_back(nullptr, &log);  // until the AVR exists: what loading says
    }
    avr_global_logger_set(log_to_bridge);
    figures.mcu = mcu_of(elf);
    if (elf_read_firmware(elf.c_str(), &firmware) != 0)
      throw DeviceError(elf, fmt::format("cannot load the image: {}", last_line()));
    if (firmware.mmcu[0]) figures.mcu = firmware.mmcu;
    avr = avr_make_mcu_by_name(figures.mcu.c_str());
    if (!avr) throw DeviceError(elf, fmt::format("simavr does not know the {}", figures.mcu));
    {
      const std::lock_guard<std::mutex> lock(g_log_mutex);
      for (auto& e : g_logs)
        if (e.second == &log) e.first = avr;
    }
    avr_init(avr);
    avr_load_firmware(avr, &firmware);
    avr->frequency = kClock;
    avr->sleep = no_sleep;
    avr->log = LOG_WARNING;
    std::uint32_t flags = 0;  // no console echo, no host-side sleeping while the UART polls
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    // simavr 1.6 times the UART's bytes with 11 bits (a parity bit that 8N1 does not have):
    // once the firmware has set its divisor, each byte takes 10 bit times as on the wire.
    for (avr_io_t* io = avr->io_port; io; io = io->next)
      if (std::strcmp(io->kind, "uart") == 0 && reinterpret_cast<avr_uart_t*>(io)->name == '0')
        uart = reinterpret_cast<avr_uart_t*>(io);
    uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_t* uart_out = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
    if (!uart || !uart_in || !uart_out)
      throw DeviceError(elf, fmt::format("the emulated {} has no UART0", figures.mcu));
    avr_irq_register_notify(uart_out, &Impl::uart_output, this);
    // The TWI is ours (see twcr()): the firmware's writes of TWCR come here.
    avr->io[AVR_DATA_TO_IO(kTwcr)].w.c = &Impl::write_twcr;
    avr->io[AVR_DATA_TO_IO(kTwcr)].w.param = this;
    avr_register_io_write(avr, uart->ubrrl.reg, &Impl::divisor_written, this);
    // The extruder's stepper driver: its STEP (PB1) and DIR (PB0) inputs.
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 1), &Impl::step_pin,
                            this);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 0), &Impl::dir_pin,
                            this);
    figures.turnaround_us.assign(kTurnaroundBins, 0);
  }

  std::string last_line() const {
    std::string s = log;
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    const std::size_t nl = s.rfind('\n');
    return nl == std::string::npos ? s : s.substr(nl + 1);
  }

  static void divisor_written(avr_t* avr, avr_io_addr_t, std::uint8_t, void* param) {
    avr_uart_t* u = static_cast<Impl*>(param)->uart;
    const unsigned divisor = avr_regbit_get(avr, u->ubrrl) | (avr_regbit_get(avr, u->ubrrh) << 8);
    const bool u2x = avr_regbit_get(avr, u->u2x);
    u->cycles_per_byte = 10ull * (u2x ? 8 : 16) * (divisor + 1);
  }

  // --- the extruder's stepper driver: a step on each rising edge of STEP, DIR high backwards
  static void step_pin(avr_irq_t*, std::uint32_t value, void* param) {
    auto* self = static_cast<Impl*>(param);
    if (value) self->owner.extruder_steps_ += self->backwards ? -1 : 1;
  }
  static void dir_pin(avr_irq_t*, std::uint32_t value, void* param) {
    static_cast<Impl*>(param)->backwards = value != 0;
  }

  // --- the line into the UART, one byte per byte time
  static avr_cycle_count_t feed(avr_t* avr, avr_cycle_count_t, void* param) {
    auto* self = static_cast<Impl*>(param);
    self->feeding = false;
    if (self->line.empty()) return 0;
    const std::uint8_t b = self->line.front();
    self->line.pop_front();
    avr_raise_irq(self->uart_in, b);
    // The byte is in UDR0 once its stop bit has come: one byte time on.
    if (self->arrivals.push(b) && self->arrivals.frame().kind == protocol::FrameKind::data &&
        protocol::message_id(self->arrivals.frame().payload, self->arrivals.frame().length) ==
            static_cast<std::uint8_t>(protocol::MessageId::set_beta))
      self->commands_in.push_back(avr->cycle + kCyclesPerByte);
    self->next_feed = avr->cycle + kCyclesPerByte;
    if (!self->line.empty()) self->schedule_feed();
    return 0;
  }
  void schedule_feed() {
    if (feeding || line.empty()) return;
    feeding = true;
    const avr_cycle_count_t at = std::max<avr_cycle_count_t>(next_feed, avr->cycle + 1);
    avr_cycle_timer_register(avr, at - avr->cycle, &Impl::feed, this);
  }

  // --- the UART to the line
  static void uart_output(avr_irq_t*, std::uint32_t value, void* param) {
    static_cast<Impl*>(param)->sent(static_cast<std::uint8_t>(value));
  }
  void sent(std::uint8_t b) {
    if (!in_frame) {
      frame_start = avr->cycle;
      in_frame = true;
    }
    if (b == 0) in_frame = false;
    if (out) out->push_back(b);
    if (!departures.push(b)) return;
    const protocol::Frame& f = departures.frame();
    if (f.kind == protocol::FrameKind::reset && f.seq == 0) {  // its start, not an answer
      if (announced) ++figures.resets;
      announced = true;
    }
    protocol::Encoders e;
    if (f.kind != protocol::FrameKind::datagram || !protocol::decode(f.payload, f.length, e))
      return;
    const std::uint16_t step = static_cast<std::uint16_t>(e.applied - applied);
    figures.commands += step <= 1000 ? step : e.applied;  // a new session counts from 0
    applied = e.applied;
    // The answer is to the newest command in before it began (the older ones it replaced).
    std::optional<avr_cycle_count_t> answered;
    while (!commands_in.empty() && commands_in.front() <= frame_start) {
      answered = commands_in.front();
      commands_in.pop_front();
    }
    if (answered) {
      const std::uint64_t us = (frame_start - *answered) * 1'000'000 / kClock;
      ++figures.turnaround_us[std::min<std::size_t>(us, kTurnaroundBins - 1)];
    }
  }

  // --- the TWI master, as the datasheet has it (ATmega328P §22.7, polled: TWIE is not
  // served). simavr 1.6's own TWI answers each step within a few cycles and reports an
  // acknowledged SLA+W as 0x28 where the datasheet has 0x18; this one takes the firmware's
  // writes of TWCR itself and answers after the bus would have carried the byte at the clock
  // the firmware set (SCL = F_CPU / (16 + 2·TWBR·4^TWPS): 9 bit times a byte, 1 a START).
  // Meanwhile TWINT reads 0 and TWSR 0xF8.
  static void write_twcr(avr_t*, avr_io_addr_t, std::uint8_t v, void* param) {
    static_cast<Impl*>(param)->twcr(v);
  }
  void twcr(std::uint8_t v) {
    std::uint8_t& reg = avr->data[kTwcr];
    const bool go = v & kTwint;  // writing 1 clears TWINT and starts what the bits say
    reg = static_cast<std::uint8_t>((v & ~kTwint) | (reg & kTwint));
    if (!(v & kTwen)) {  // off: the bus is released
      selected = -1;     // the bus released
      twi = TwiState::idle;
      reg = static_cast<std::uint8_t>(reg & ~kTwint);
      set_twsr(kTwiNoState);
      avr_cycle_timer_cancel(avr, &Impl::twi_done, this);
      return;
    }
    if (!go) return;
    reg = static_cast<std::uint8_t>(reg & ~kTwint);
    set_twsr(kTwiNoState);
    if (v & kTwsta) {
      const bool repeated = twi != TwiState::idle;
      twi = TwiState::addressing;
      finish(1, repeated ? kTwiRepeatedStart : kTwiStart);
      return;
    }
    if (v & kTwsto) {
      selected = -1;  // the bus released
      twi = TwiState::idle;
      reg = static_cast<std::uint8_t>(reg & ~kTwsto);  // the STOP is sent at once
      return;
    }
    const std::uint8_t d = avr->data[kTwdr];
    ++figures.bus_bytes;
    switch (twi) {
      case TwiState::addressing: {
        const int board = (d >> 1) - kFirstAddress;
        const bool ack = board >= 0 && board < sim::Robot::kBoards;
        selected = ack ? board : -1;
        const bool read = d & 1;
        if (!read) register_set = false;
        twi = read ? TwiState::receiving : TwiState::transmitting;
        finish(9, read ? (ack ? 0x40 : 0x48) : (ack ? 0x18 : 0x20));
        break;
      }
      case TwiState::transmitting:
        if (selected >= 0) {
          if (!register_set) {
            reg_pointer = d;
            register_set = true;
          } else if (reg_pointer < sim::Md25::kRegisters) {
            owner.robot_.board(selected).write(reg_pointer++, d);
          }
        }
        finish(9, selected >= 0 ? 0x28 : 0x30);
        break;
      case TwiState::receiving: {
        std::uint8_t byte = 0xFF;  // nobody drives the bus: it reads high
        if (selected >= 0 && reg_pointer < sim::Md25::kRegisters)
          byte = owner.robot_.board(selected).read(reg_pointer++);
        received = byte;
        finish(9, (v & kTwea) ? 0x50 : 0x58);
        break;
      }
      case TwiState::idle:
        --figures.bus_bytes;
        set_twsr(0x00);  // a byte with no START before it: bus error
        reg = static_cast<std::uint8_t>(reg | kTwint);
        break;
    }
  }
  void set_twsr(std::uint8_t status) {
    avr->data[kTwsr] = static_cast<std::uint8_t>(status | (avr->data[kTwsr] & 0x03));
  }
  void finish(unsigned bits, std::uint8_t status) {
    done_status = status;
    const unsigned prescale = 1u << (2 * (avr->data[kTwsr] & 0x03));
    const avr_cycle_count_t bit = 16 + 2ull * avr->data[kTwbr] * prescale;
    avr_cycle_timer_cancel(avr, &Impl::twi_done, this);
    avr_cycle_timer_register(avr, bits * bit, &Impl::twi_done, this);
  }
  static avr_cycle_count_t twi_done(avr_t* avr, avr_cycle_count_t, void* param) {
    auto* self = static_cast<Impl*>(param);
    if (self->done_status == 0x50 || self->done_status == 0x58) avr->data[kTwdr] = self->received;
    self->set_twsr(self->done_status);
    avr->data[kTwcr] = static_cast<std::uint8_t>(avr->data[kTwcr] | kTwint);
    return 0;
  }
  // --- a millisecond of the AVR
  void run(std::vector<std::uint8_t>& sink) {
    out = &sink;
    const avr_cycle_count_t until = ms_start + kCyclesPerMs;
    if (avr->cycle < until)  // the emulator's sleep ends here, not at the next interrupt
      avr_cycle_timer_register(avr, until - avr->cycle, &Impl::boundary, this);
    while (avr->cycle < until) {
      const int before = avr->state;
      const avr_cycle_count_t c0 = avr->cycle;
      const int state = avr_run(avr);
      // The call that runs `sleep` also jumps the clock to the next event: of it, only the
      // instruction (1 cycle) was awake.
      if (before == cpu_Running)
        figures.awake_cycles += state == cpu_Sleeping ? 1 : avr->cycle - c0;
      if (state == cpu_Done || state == cpu_Crashed) {
        out = nullptr;
        throw DeviceError(elf, fmt::format("the firmware {} at pc 0x{:04x} after {:.3f} s{}",
                                           state == cpu_Done ? "stopped" : "crashed", avr->pc,
                                           static_cast<double>(avr->cycle) / kClock,
                                           log.empty() ? "" : ": " + last_line()));
      }
    }
    ms_start = until;
    figures.cycles = avr->cycle;
    out = nullptr;
  }
  static avr_cycle_count_t boundary(avr_t*, avr_cycle_count_t, void*) { return 0; }

  FirmwareBridge& owner;
  std::string elf;
  elf_firmware_t firmware{};
  avr_t* avr = nullptr;
  avr_irq_t* uart_in = nullptr;
  avr_uart_t* uart = nullptr;
  std::string log;
  FirmwareFigures figures;

  std::deque<std::uint8_t> line;  // from the host, not yet into the UART
  bool feeding = false;
  avr_cycle_count_t next_feed = 0, ms_start = 0;
  std::vector<std::uint8_t>* out = nullptr;

  protocol::FrameDecoder arrivals, departures;  // only to measure
  std::deque<avr_cycle_count_t> commands_in;    // set_beta's last bytes in, not answered yet
  avr_cycle_count_t frame_start = 0;
  bool in_frame = false, announced = false, backwards = false;
  std::uint16_t applied = 0;

  enum class TwiState { idle, addressing, transmitting, receiving } twi = TwiState::idle;
  std::uint8_t done_status = 0, received = 0;
  int selected = -1;  // the board addressed, -1: none
  std::uint8_t reg_pointer = 0;
  bool register_set = false;
};

FirmwareBridge::FirmwareBridge(const Config& config, const std::string& elf)
    : SimulatedBridge(config), impl_(std::make_unique<Impl>(*this, elf)) {
  if (!std::ifstream(elf)) throw DeviceError(elf, "cannot open the firmware image");
  impl_->load();
}

FirmwareBridge::~FirmwareBridge() = default;

void FirmwareBridge::run_ms(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) {
  impl_->line.insert(impl_->line.end(), in.begin(), in.end());
  impl_->schedule_feed();
  impl_->run(out);
}

void FirmwareBridge::restart() {
  Impl& i = *impl_;
  avr_reset(i.avr);  // cancels the UART's timers and ours
  i.line.clear();
  i.feeding = false;
  i.commands_in.clear();
  i.in_frame = false;
  i.departures = protocol::FrameDecoder();
  i.arrivals = protocol::FrameDecoder();
  i.ms_start = i.avr->cycle;
  i.next_feed = i.avr->cycle;
}

const FirmwareFigures& FirmwareBridge::figures() const { return impl_->figures; }

std::string FirmwareBridge::last_log() const { return impl_->last_line(); }

std::string FirmwareBridge::activity() const {
  const FirmwareFigures& f = impl_->figures;
  return fmt::format("{} commands, AVR load {:.1f} %", f.commands, 100 * f.load());
}

std::string FirmwareBridge::summary() const {
  const FirmwareFigures& f = impl_->figures;
  return fmt::format(
      "the firmware on an emulated {} answered {} commands; AVR load {:.1f} %, turnaround "
      "p50/p99/max {:.0f}/{:.0f}/{:.0f} µs, {:.1f} I2C bytes a command, extruder at {} steps{}",
      f.mcu, f.commands, 100 * f.load(), f.turnaround(0.5), f.turnaround(0.99), f.turnaround(1.0),
      f.commands ? double(f.bus_bytes) / double(f.commands) : 0.0,
      format_signed_count(extruder_steps()),
      f.resets ? fmt::format(", {} restarts", f.resets) : std::string());
}

}  // namespace mmprint::avr
