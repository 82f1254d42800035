#pragma once
/// @file Per-stage CPU timing of the odometry: one scope object per stage.

#include <chrono>
#include <ctime>

namespace fire_livwo {

/// CPU time of the calling thread [ms] (steady clock where the platform has no thread clock):
/// what one core spends on a stage, whatever else the machine runs.
inline double thread_cpu_ms() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0) {
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  }
#endif
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Adds the CPU time between its construction and its destruction to `sink` [ms].
class ScopedStageTimer {
 public:
  explicit ScopedStageTimer(double& sink) : sink_(sink), t0_(thread_cpu_ms()) {}
  ~ScopedStageTimer() { sink_ += thread_cpu_ms() - t0_; }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;

 private:
  double& sink_;
  double t0_;
};

}  // namespace fire_livwo
