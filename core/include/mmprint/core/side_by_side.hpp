// Two pieces of work at once: one on the caller's thread, the other on a worker thread kept
// for it — for the stereo pair's two images (each camera's rendering in the simulator, each
// image's search in the host), which need nothing of each other. On the 2-core hosts mmprint
// runs on, a pair then takes the longer of the two, not their sum (bench_print). OpenCV's own
// thread pool, which splits each small call, cost more than it saved (host/vision_main.cpp).
//
// One worker for the process (shared(): the second core), the simulator's cameras and the
// host's search taking turns on it; a caller that finds it taken does both halves itself.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace mmprint {

class SideBySide {
 public:
  SideBySide();
  ~SideBySide();
  SideBySide(const SideBySide&) = delete;
  SideBySide& operator=(const SideBySide&) = delete;

  // The process's.
  static SideBySide& shared();

  // work(0) here and work(1) on the worker (or here too, after work(0), when another caller
  // has the worker); returns when both are done, rethrowing what either threw (the caller's
  // first).
  void run(const std::function<void(int)>& work);

 private:
  void serve();
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  std::exception_ptr error_;       // the worker's, published with busy_ = false
  std::atomic<bool> busy_{false};  // a job is the worker's
  std::atomic<bool> quit_{false};
  std::atomic<bool> taken_{false};  // a caller has the worker
  std::thread worker_;              // last: started once the rest is there
};

}  // namespace mmprint
