#pragma once
/// @file A bounded single-producer queue per consumer: `run --modes` reads (or simulates) the
/// stream once and hands every measurement, shared and read-only, to each mode's thread. The
/// producer blocks while a queue is full, so memory stays bounded by the slowest mode; a consumer
/// that gave up (an error, or a failed run) is abandoned and no longer blocks the others.
///
/// Consumers take the items in batches: a consumer is woken once `batch` items wait (or the queue
/// is closed) and then takes all of them under one lock. Handing over every IMU sample on its own
/// woke each mode's thread 200 times a second for one sample: with eight modes on two cores the
/// main job made 3.3 million context switches (31 s of system time) and left a core idle an
/// eighth of the time.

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
  using Item = std::shared_ptr<const Measurement>;

  /// @param capacity  items the queue holds at most (the producer waits beyond)
  /// @param batch     items that wake the consumer (1: every item; clamped to [1, capacity])
  explicit MeasurementQueue(std::size_t capacity, std::size_t batch = 1)
      : capacity_(capacity < 1 ? 1 : capacity),
        batch_(batch < 1 ? 1 : (batch > capacity_ ? capacity_ : batch)) {}

  /// Appends (blocks while full); dropped when the consumer abandoned the queue.
  void push(Item m) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return abandoned_ || items_.size() < capacity_; });
    if (abandoned_) return;
    items_.push_back(std::move(m));
    if (items_.size() >= batch_) not_empty_.notify_one();
  }
  /// No more items will come (the consumer gets what waits, however few).
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    not_empty_.notify_one();
  }
  /// Waits until a batch waits or the queue is closed, then moves every waiting item into `out`
  /// (replacing its contents), in push order. False once closed and drained.
  bool pop_all(std::deque<Item>& out) {
    out.clear();
    std::unique_lock<std::mutex> lock(mutex_);
    not_empty_.wait(lock, [&] { return closed_ || items_.size() >= batch_; });
    if (items_.empty()) return false;
    out.swap(items_);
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
  std::size_t batch_;
  std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<Item> items_;
  bool closed_ = false;
  bool abandoned_ = false;
};

}  // namespace fire_livwo::app
