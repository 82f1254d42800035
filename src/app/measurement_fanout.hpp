#pragma once
/// @file A bounded single-producer queue per consumer: `run --modes` reads (or simulates) the
/// stream once and hands every measurement, shared and read-only, to each mode's thread. The
/// producer blocks while a queue is full, so memory stays bounded by the slowest mode; a consumer
/// that gave up (an error) is abandoned and no longer blocks the others.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>

#include <fire_livwo/sensors/measurement.hpp>

namespace fire_livwo::app {

/// One consumer's queue.
class MeasurementQueue {
 public:
  explicit MeasurementQueue(std::size_t capacity) : capacity_(capacity) {}

  /// Appends (blocks while full); dropped when the consumer abandoned the queue.
  void push(std::shared_ptr<const Measurement> m) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return abandoned_ || items_.size() < capacity_; });
    if (abandoned_) return;
    items_.push_back(std::move(m));
    not_empty_.notify_one();
  }
  /// No more items will come.
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    not_empty_.notify_one();
  }
  /// The next item; false once closed and drained.
  bool pop(std::shared_ptr<const Measurement>& m) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_empty_.wait(lock, [&] { return closed_ || !items_.empty(); });
    if (items_.empty()) return false;
    m = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return true;
  }
  /// The consumer stops reading: later pushes are dropped, the producer is released.
  void abandon() {
    std::lock_guard<std::mutex> lock(mutex_);
    abandoned_ = true;
    items_.clear();
    not_full_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<std::shared_ptr<const Measurement>> items_;
  bool closed_ = false;
  bool abandoned_ = false;
};

}  // namespace fire_livwo::app
