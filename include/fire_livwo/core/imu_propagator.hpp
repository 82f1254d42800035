#pragma once
/// @file Forward propagation of a filter through buffered IMU samples to a target time (the end of
/// a LiDAR scan), recording the PoseTrack that undistortion needs. Each interval between two
/// samples is propagated with both of them (see ImuProcessModel); the last partial interval up to
/// the target uses a sample interpolated at the target time when a later sample is buffered, else
/// holds the last one.
///
/// A step the filter refuses (PredictStatus other than kApplied, e.g. a finite but absurd sample
/// whose propagation overflows) leaves the state, its covariance and time() where they were: the
/// filter never claims to be at a time it did not propagate to. The refused step's end sample is
/// dropped and counted; the next sample is propagated from time() with the sample in force there,
/// so the skipped span is bridged by one longer interval whose process noise is the
/// continuous-time noise of the whole span (ImuProcessModel: white noise σ²/Δt held over Δt,
/// random walks σ²Δt). No ad-hoc inflation is needed and none is invented. When the refused step
/// was the last one, time() stays before the target and the report says so (reached_target).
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
  int steps = 0;                ///< predict() calls applied
  int failed_steps = 0;         ///< predict() calls refused; their end samples were dropped
  double max_step_s = 0.0;      ///< longest interval propagated [s]
  bool gap_exceeded = false;    ///< some attempted interval was longer than max_gap_s (IMU dropout)
  bool target_in_past = false;  ///< t_target was before the filter time: nothing done
  bool reached_target = false;  ///< the filter state is at t_target after the call
  double t_reached = 0.0;       ///< time of the filter state after the call [s] (= time())
  /// Why the last refused step was refused (kApplied when none was).
  PredictStatus last_failure = PredictStatus::kApplied;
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
    last_stamp_ = t;
    current_ = current;
    current_.t = t;
    buffer_.clear();
    started_ = true;
  }
  /// True once reset() was called.
  bool started() const { return started_; }
  /// Time of the filter state [s]: the last time the filter was actually propagated to.
  double time() const { return t_; }
  /// The process model of propagate_to(filter, t_target, track).
  const ImuProcessModel& model() const { return model_; }
  /// Samples waiting beyond the filter time.
  std::size_t buffered() const { return buffer_.size(); }
  /// Samples rejected by add(): non-finite values or stamps not after the previous sample.
  int rejected_samples() const { return rejected_; }

  /// Buffers a sample. Returns false (and counts it) when it is not finite or its stamp does not
  /// increase — a time stamp that goes backwards never reaches the filter.
  bool add(const ImuSample& s) {
    if (!std::isfinite(s.t) || !s.gyro.allFinite() || !s.acc.allFinite() ||
        ((started_ || !buffer_.empty()) && !(s.t > last_stamp_))) {
      ++rejected_;
      return false;
    }
    buffer_.push_back(s);
    last_stamp_ = s.t;
    return true;
  }

  /// Propagates `filter` from time() to t_target with the propagator's ImuProcessModel,
  /// consuming buffered samples up to t_target. When `track` is given it is cleared and receives
  /// one knot per applied step plus a final knot at the reached time.
  template <class State>
  PropagationReport propagate_to(IteratedEskf<State>& filter, double t_target,
                                 PoseTrack* track = nullptr) {
    return propagate_to(filter, model_, t_target, track);
  }

  /// The same with another process model over ImuInput (e.g. AugmentedProcessModel for states
  /// with extra components): `model.propagate(x, u, dt, F, Q)` as IteratedEskf::predict() wants
  /// and `model.motion(x, u, dt)` returning the ImuIntervalMotion recorded in the track.
  template <class State, class Model>
  PropagationReport propagate_to(IteratedEskf<State>& filter, const Model& model, double t_target,
                                 PoseTrack* track = nullptr) {
    PropagationReport report;
    if (track != nullptr) track->clear();
    if (!(t_target >= t_)) {
      report.target_in_past = true;
      report.t_reached = t_;
      return report;
    }
    while (!buffer_.empty() && buffer_.front().t <= t_target) {
      const ImuSample next = buffer_.front();
      buffer_.pop_front();
      step(filter, model, next, track, report);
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
      step(filter, model, end, track, report);
    }
    report.t_reached = t_;
    report.reached_target = t_ == t_target;
    if (track != nullptr) {
      // The final knot holds the motion of the sample in force at the reached time, so rates and
      // velocities at (and just beyond) the end come from the last reading, not from zero motion.
      const State& x = filter.state();
      const ImuIntervalMotion m = model.motion(x, ImuInput::held(current_.gyro, current_.acc), 0.0);
      track->push_back(knot(x, t_, m));
    }
    return report;
  }

 private:
  template <class State>
  static TrackKnot knot(const State& x, double t, const ImuIntervalMotion& m) {
    TrackKnot k;
    k.t = t;
    k.R_G_I = x.template get<nav::R_G_I>();
    k.p_G_I = x.template get<nav::p_G_I>();
    k.v_G = x.template get<nav::v_G>();
    k.omega_I = m.omega_I;
    k.acc_G = m.acc_G;
    k.b_g = x.template get<nav::b_g>();
    return k;
  }

  // One interval from time() to next.t. Applied: the knot at time() is recorded and the filter
  // time moves to next.t. Refused: state, time() and the sample in force stay; `next` is dropped.
  template <class State, class Model>
  void step(IteratedEskf<State>& filter, const Model& model, const ImuSample& next,
            PoseTrack* track, PropagationReport& report) {
    const double dt = next.t - t_;
    const ImuInput u = ImuInput::between(current_, next);
    if (dt > max_gap_s_) report.gap_exceeded = true;
    const bool record = track != nullptr && dt > 0.0;
    if (record) track->push_back(knot(filter.state(), t_, model.motion(filter.state(), u, dt)));
    const PredictResult r = filter.predict(model, u, dt);
    if (!r.applied()) {
      if (record) track->pop_back();  // no knot for a step that did not happen
      ++report.failed_steps;
      report.last_failure = r.status;
      return;
    }
    ++report.steps;
    report.max_step_s = std::max(report.max_step_s, dt);
    t_ = next.t;
    current_ = next;
  }

  ImuProcessModel model_;
  double max_gap_s_;
  double t_ = 0.0;           // time of the filter state
  double last_stamp_ = 0.0;  // newest stamp accepted (consumed or buffered)
  ImuSample current_;        // the sample in force at t_
  std::deque<ImuSample> buffer_;
  bool started_ = false;
  int rejected_ = 0;
};

}  // namespace fire_livwo
