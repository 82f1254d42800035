#pragma once
/// @file Forward propagation of a filter through buffered IMU samples to a target time (the end of
/// a LiDAR scan), recording the PoseTrack that undistortion needs. Each interval between two
/// samples is propagated with both of them (see ImuProcessModel); the last partial interval up to
/// the target uses a sample interpolated at the target time when a later sample is buffered, else
/// holds the last one.

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_process_model.hpp>
#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/core/pose_track.hpp>

#include <algorithm>
#include <cmath>
#include <deque>

namespace fire_livwo {

/// What one propagate_to() call did; nothing is dropped silently.
struct PropagationReport {
  int steps = 0;              ///< predict() calls applied
  int failed_steps = 0;       ///< predict() calls the filter refused (non-finite result)
  double max_step_s = 0.0;    ///< longest interval propagated [s]
  bool gap_exceeded = false;  ///< some interval was longer than max_gap_s (IMU dropout)
  bool target_in_past = false;  ///< t_target was before the filter time: nothing done
};

/// Buffers IMU samples and propagates an IteratedEskf through them.
class ImuPropagator {
 public:
  /// @param model      process model (noise figures)
  /// @param max_gap_s  intervals longer than this are reported as gaps [s]
  explicit ImuPropagator(const ImuProcessModel& model = ImuProcessModel{}, double max_gap_s = 0.05)
      : model_(model), max_gap_s_(max_gap_s) {}

  /// Sets the filter time and the sample in force at that time (e.g. the initialiser's last).
  void reset(double t, const ImuSample& current) {
    t_ = t;
    current_ = current;
    current_.t = t;
    buffer_.clear();
    started_ = true;
  }
  /// True once reset() was called.
  bool started() const { return started_; }
  /// Time of the filter state [s].
  double time() const { return t_; }
  /// Samples waiting beyond the filter time.
  std::size_t buffered() const { return buffer_.size(); }
  /// Samples rejected by add(): non-finite values or stamps not after the previous sample.
  int rejected_samples() const { return rejected_; }

  /// Buffers a sample. Returns false (and counts it) when it is not finite or its stamp does not
  /// increase — a time stamp that goes backwards never reaches the filter.
  bool add(const ImuSample& s) {
    const double last = buffer_.empty() ? t_ : buffer_.back().t;
    if (!std::isfinite(s.t) || !s.gyro.allFinite() || !s.acc.allFinite() ||
        ((started_ || !buffer_.empty()) && !(s.t > last))) {
      ++rejected_;
      return false;
    }
    buffer_.push_back(s);
    return true;
  }

  /// Propagates `filter` from time() to t_target, consuming buffered samples up to t_target.
  /// When `track` is given it is cleared and receives one knot per step plus the final state.
  template <class State>
  PropagationReport propagate_to(IteratedEskf<State>& filter, double t_target,
                                 PoseTrack* track = nullptr) {
    PropagationReport report;
    if (track != nullptr) track->clear();
    if (!(t_target >= t_)) {
      report.target_in_past = true;
      return report;
    }
    while (!buffer_.empty() && buffer_.front().t <= t_target) {
      const ImuSample next = buffer_.front();
      buffer_.pop_front();
      step(filter, next, track, report);
    }
    if (t_target > t_) {
      ImuSample end = current_;
      if (!buffer_.empty()) {  // interpolate the sample at t_target
        const ImuSample& after = buffer_.front();
        const double w = (t_target - current_.t) / (after.t - current_.t);
        end.gyro = (1.0 - w) * current_.gyro + w * after.gyro;
        end.acc = (1.0 - w) * current_.acc + w * after.acc;
      }
      end.t = t_target;
      step(filter, end, track, report);
    }
    if (track != nullptr) track->push_back(knot(filter.state(), t_, Vec3d::Zero(), Vec3d::Zero()));
    return report;
  }

 private:
  template <class State>
  static TrackKnot knot(const State& x, double t, const Vec3d& omega, const Vec3d& acc_G) {
    TrackKnot k;
    k.t = t;
    k.R_G_I = x.template get<nav::R_G_I>();
    k.p_G_I = x.template get<nav::p_G_I>();
    k.v_G = x.template get<nav::v_G>();
    k.omega_I = omega;
    k.acc_G = acc_G;
    return k;
  }

  template <class State>
  void step(IteratedEskf<State>& filter, const ImuSample& next, PoseTrack* track,
            PropagationReport& report) {
    const double dt = next.t - t_;
    const ImuInput u = ImuInput::between(current_, next);
    if (track != nullptr && dt > 0.0) {
      const State& x = filter.state();
      const ImuIntervalMotion m = ImuProcessModel::motion(x, u, dt);
      track->push_back(knot(x, t_, m.omega_I, m.acc_G));
    }
    const PredictResult r = filter.predict(model_, u, dt);
    if (r.applied()) {
      ++report.steps;
    } else {
      ++report.failed_steps;
    }
    report.max_step_s = std::max(report.max_step_s, dt);
    if (dt > max_gap_s_) report.gap_exceeded = true;
    t_ = next.t;
    current_ = next;
  }

  ImuProcessModel model_;
  double max_gap_s_;
  double t_ = 0.0;
  ImuSample current_;
  std::deque<ImuSample> buffer_;
  bool started_ = false;
  int rejected_ = 0;
};

}  // namespace fire_livwo
