#include "mmprint/core/side_by_side.hpp"

namespace mmprint {

namespace {
// A few microseconds' spin for `ready()` before the caller sleeps on it: whether it became
// ready. (Spins of 50 to 500 µs, meant to save a sleeping thread's wake-up, made
// print --sim --fast no faster and kept the second core busy.)
template <typename Ready>
bool spin(Ready ready) {
  for (int i = 0; i < 64; ++i) {
    if (ready()) return true;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  return ready();
}
}  // namespace

SideBySide::SideBySide() : worker_([this] { serve(); }) {}

SideBySide::~SideBySide() {
  quit_.store(true, std::memory_order_release);
  { std::lock_guard lock(mutex_); }  // a worker about to sleep sees quit_, or is woken
  wake_.notify_one();
  worker_.join();
}

void SideBySide::serve() {
  for (;;) {
    const auto called = [this] {
      return busy_.load(std::memory_order_acquire) || quit_.load(std::memory_order_acquire);
    };
    if (!spin(called)) {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, called);
    }
    if (quit_.load(std::memory_order_acquire)) return;
    try {
      (*job_)(1);
    } catch (...) {
      error_ = std::current_exception();
    }
    busy_.store(false, std::memory_order_release);
    { std::lock_guard lock(mutex_); }  // a caller about to sleep sees busy_, or is woken
    done_.notify_one();
  }
}

SideBySide& SideBySide::shared() {
  static SideBySide lanes;
  return lanes;
}

void SideBySide::run(const std::function<void(int)>& work) {
  if (taken_.exchange(true, std::memory_order_acquire)) {  // another caller's: both here
    work(0);
    work(1);
    return;
  }
  struct Release {
    std::atomic<bool>& taken;
    ~Release() { taken.store(false, std::memory_order_release); }
  } release{taken_};
  job_ = &work;
  error_ = nullptr;
  busy_.store(true, std::memory_order_release);
  { std::lock_guard lock(mutex_); }
  wake_.notify_one();
  std::exception_ptr mine;
  try {
    work(0);
  } catch (...) {
    mine = std::current_exception();
  }
  const auto finished = [this] { return !busy_.load(std::memory_order_acquire); };
  if (!spin(finished)) {
    std::unique_lock lock(mutex_);
    done_.wait(lock, finished);
  }
  std::exception_ptr theirs = error_;
  error_ = nullptr;
  job_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (theirs) std::rethrow_exception(theirs);
}

}  // namespace mmprint
