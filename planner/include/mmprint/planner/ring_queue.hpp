// A FIFO over a growable ring of slots: push and pop without allocating once it has grown to
// the most it ever held (std::deque allocates a block every few large elements).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace mmprint::planner {

template <class T>
class RingQueue {
 public:
  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  T& front() { return slots_[head_]; }
  const T& front() const { return slots_[head_]; }
  T& back() { return slots_[(head_ + count_ - 1) % slots_.size()]; }
  const T& operator[](std::size_t i) const { return slots_[(head_ + i) % slots_.size()]; }

  void push_back(const T& v) {
    if (count_ == slots_.size()) grow();
    slots_[(head_ + count_) % slots_.size()] = v;
    ++count_;
  }
  void pop_front() {
    head_ = (head_ + 1) % slots_.size();
    --count_;
  }

 private:
  void grow() {
    std::vector<T> bigger(slots_.empty() ? 16 : 2 * slots_.size());
    for (std::size_t i = 0; i < count_; ++i) bigger[i] = std::move(slots_[(head_ + i) % slots_.size()]);
    slots_ = std::move(bigger);
    head_ = 0;
  }
  std::vector<T> slots_;
  std::size_t head_ = 0, count_ = 0;
};

}  // namespace mmprint::planner
