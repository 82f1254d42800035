// `fire_livwo run`'s bookkeeping and outputs (see run_report.hpp).
#include "run_report.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/eval/interpolate.hpp>
#include <fire_livwo/eval/metrics_json.hpp>
#ifdef FIRE_LIVWO_HAVE_LIV
#include <fire_livwo/fusion/full_odometry.hpp>
#endif

#include "command_registry.hpp"

namespace fire_livwo::app {
namespace {

/// χ²(3) at 95 %: a consistent filter's position NEES stays below it on 95 % of the frames.
constexpr double kChi2Dof3P95 = 7.815;

/// Nearest-rank percentile, NaN when empty.
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::min<double>(
      static_cast<double>(v.size() - 1), std::ceil(q * static_cast<double>(v.size())) - 1.0));
  return v[std::max<std::size_t>(k, 0)];
}

/// 100·a/b, NaN when b = 0.
double percent(std::size_t a, std::size_t b) {
  return b > 0 ? 100.0 * static_cast<double>(a) / static_cast<double>(b)
               : std::numeric_limits<double>::quiet_NaN();
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}

}  // namespace

void RunRecorder::fail(double t, const std::string& why) {
  if (failed_) return;
  failed_ = true;
  failure_reason_ = why;
  failure_t_ = t;
}

template <class State>
void RunRecorder::record(const OdometryFrameResult<State>& r) {
  static_assert(State::template offset<nav::p_G_I>() == NavState::offset<nav::p_G_I>() &&
                    State::template offset<nav::R_G_I>() == NavState::offset<nav::R_G_I>(),
                "the navigation components come first in every odometry state");
  ++frames_;
  lio_ms_total_ += r.timing.total_ms;
  imu_rejected_ += static_cast<std::size_t>(r.imu_rejected);
  imu_gaps_ += r.imu_gap ? 1 : 0;
  if (r.status == LioStatus::kInitialising) {
    ++n_init_;
    return;
  }
  by_reason_[static_cast<std::size_t>(r.reason)]++;
  frame_ms_.push_back(r.timing.total_ms);
  if (r.status == LioStatus::kOk) {
    ++n_ok_;
    prop_ms_.push_back(r.timing.propagate_ms);
    prep_ms_.push_back(r.timing.prepare_ms);
    upd_ms_.push_back(r.timing.update_ms);
    map_ms_.push_back(r.timing.map_ms);
    matched_.push_back(r.counts.matched);
    iters_.push_back(r.update.iterations);
  } else if (r.status == LioStatus::kNoUpdate) {
    ++n_no_update_;
  }
  n_map_written_ += r.map_written ? 1 : 0;
  lidar_points_ += r.counts.valid + r.counts.dropped_echo;
  echoes_ += r.counts.dropped_echo;
  echo_skipped_ += r.counts.echo_filter_skipped ? 1 : 0;
  switch (r.tracking) {
    case TrackingState::kTracking:
      ++n_tracking_;
      break;
    case TrackingState::kDegraded:
      ++n_degraded_;
      break;
    case TrackingState::kLost:
      ++n_lost_;
      break;
  }
  const bool lost = r.tracking == TrackingState::kLost;
  if (lost && !was_lost_) ++times_lost_;
  was_lost_ = lost;
  consecutive_lost_ = lost ? consecutive_lost_ + 1 : 0;
  consecutive_solver_ = r.reason == LioNoUpdateReason::kSolverFailed ? consecutive_solver_ + 1 : 0;
  if (!(estimate_.empty() || r.t > estimate_.back().t)) return;  // refused frame: no new pose
  estimate_.push_back(StampedPose{r.t, r.T_G_I.p, Eigen::Quaterniond(r.T_G_I.R)});
  if (!std::isfinite(first_t_)) first_t_ = r.t;
  last_t_ = r.t;

  FrameRow row;
  row.t = r.t;
  row.status = to_string(r.status);
  row.reason = to_string(r.reason);
  row.tracking = to_string(r.tracking);
  row.mode = to_string(r.decision.mode);
  row.p = r.T_G_I.p;
  const Eigen::Matrix3d P_pp = r.covariance.template block<3, 3>(NavState::offset<nav::p_G_I>(),
                                                                 NavState::offset<nav::p_G_I>());
  row.sigma = P_pp.diagonal().cwiseMax(0.0).cwiseSqrt();
  row.sigma_max = std::sqrt(
      std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P_pp, Eigen::EigenvaluesOnly)
                        .eigenvalues()
                        .maxCoeff()));
  {
    // Right perturbation R̂ = R Exp(δθ): the error as a rotation of G is δφ = R̂ δθ.
    const int a0 = NavState::offset<nav::R_G_I>();
    const Eigen::Matrix3d P_att =
        r.T_G_I.R * r.covariance.template block<3, 3>(a0, a0) * r.T_G_I.R.transpose();
    row.att_sigma = P_att.diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  row.s = truth_.s_at(r.t);
  if (const auto g = interpolate_pose(truth_.poses, r.t)) {
    row.err = r.T_G_I.p - g->p_G_I;
    row.att_err = so3::Log(Eigen::Matrix3d(r.T_G_I.R * g->q_G_I.toRotationMatrix().transpose()));
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(P_pp);
    if (ldlt.info() == Eigen::Success) row.nees = row.err.dot(ldlt.solve(row.err));
  }
  if (r.geometric_evaluated) {
    row.o_g = r.geometric.observability;
    row.s_p = r.geometric.s_p();
    row.s_r = r.geometric.s_r();
    row.o_g_threshold = r.geometric.threshold;
  }
  row.d_g = r.decision.geometric_degenerate ? 1 : 0;
  row.d_v_policy = r.decision.visual_degenerate ? 1 : 0;
  const ChannelReport& lidar = r.channel(ChannelKind::kLidar);
  row.dropped = lidar.dropped_directions;
  row.weak = lidar.weakest_direction;
  row.lambda = lidar.eigenvalues;
  row.range_m = lidar.range_m;
  {
    const int p0 = NavState::offset<nav::p_G_I>();
    const Eigen::Vector3d d = row.weak.tail<3>();
    row.info_weak = d.dot(r.update.information.template block<3, 3>(p0, p0) * d);
  }
  row.iterations = r.update.iterations;
  row.converged = r.update.converged ? 1 : 0;
  row.map_written = r.map_written ? 1 : 0;
  row.valid = r.counts.valid;
  row.echoes = r.counts.dropped_echo;
  row.downsampled = r.counts.downsampled;
  row.offered = lidar.offered;
  row.matched_first = lidar.matched_first;
  row.matched = lidar.matched;
  row.noise_scale = lidar.noise_scale;
  const ChannelReport& wheel = r.channel(ChannelKind::kWheel);
  row.wheel_used = wheel.matched;
  row.wheel_chi2 = wheel.chi2;
  if constexpr (State::template has<nav::s_W>() && State::template has<nav::p_I_W>()) {
    const int s0 = State::template offset<nav::s_W>();
    const int l0 = State::template offset<nav::p_I_W>();
    row.wheel_scale = r.state.template get<nav::s_W>()(0);
    row.wheel_scale_sigma = std::sqrt(std::max(0.0, r.covariance(s0, s0)));
    row.lever_arm = r.state.template get<nav::p_I_W>();
    row.lever_arm_sigma =
        r.covariance.template block<3, 3>(l0, l0).diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  {
    const int v0 = NavState::offset<nav::v_G>();
    const Eigen::Vector3d v = r.state.template get<nav::v_G>();
    row.speed = v.norm();
    row.vel_err = (v - truth_.velocity_at(r.t)).norm();
    row.vel_sigma_max = std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(
                          r.covariance.template block<3, 3>(v0, v0), Eigen::EigenvaluesOnly)
                          .eigenvalues()
                          .maxCoeff()));
  }
  const ChannelReport& doppler = r.channel(ChannelKind::kDoppler);
  row.doppler_used = doppler.matched;
  row.doppler_nis = doppler.chi2;
  row.radar_matched = r.channel(ChannelKind::kRadar).matched;
  const ChannelReport& camera = r.channel(ChannelKind::kCamera);
  row.o_v = camera.observability;
  row.d_v = std::isfinite(camera.observability) && camera.degenerate ? 1 : 0;
  row.camera_patches = camera.matched;
  row.camera_used = camera.matched > 0 ? 1 : 0;
  row.timing = r.timing;
  rows_.push_back(row);
  check_failure(r, row);
}

template <class State>
void RunRecorder::check_failure(const OdometryFrameResult<State>& r, const FrameRow& row) {
  if (!r.state.all_finite() || !r.covariance.allFinite()) fail(r.t, "non-finite state");
  if (consecutive_solver_ >= 3) fail(r.t, "update solver failed 3 frames in a row");
  if (consecutive_lost_ >= criterion_.lost_frames) {
    fail(r.t, "lost for " + std::to_string(consecutive_lost_) + " frames (" +
                  (r.reason == LioNoUpdateReason::kNone ? std::string("no recovery")
                                                        : std::string(to_string(r.reason))) +
                  ")");
  }
  if (row.sigma_max > criterion_.max_sigma_m) {
    fail(r.t, "position sigma " + std::to_string(row.sigma_max) + " m above --max-sigma");
  }
  const double e = row.err.norm();
  if (std::isfinite(e) && std::isfinite(row.s) &&
      e > std::max(criterion_.max_err_m, 0.01 * criterion_.max_err_pct * row.s)) {
    fail(r.t, "position error " + std::to_string(e) +
                  " m above max(--max-err, --max-err-pct of distance)");
  }
}

template void RunRecorder::record<NavState>(const OdometryFrameResult<NavState>&);
template void RunRecorder::record<LiwState>(const OdometryFrameResult<LiwState>&);
#ifdef FIRE_LIVWO_HAVE_LIV
template void RunRecorder::record<LivState>(const OdometryFrameResult<LivState>&);
template void RunRecorder::record<FullState>(const OdometryFrameResult<FullState>&);
#endif

void RunRecorder::evaluate() {
  StampedTrajectory scored;
  for (const StampedPose& p : estimate_) {
    if (failed_ && p.t > failure_t_) break;
    scored.push_back(p);
  }
  std::vector<ControlPointRef> cps;
  for (const ControlPointRef& c : truth_.control_points) {
    if (!failed_ || c.t <= failure_t_) cps.push_back(c);
  }
  if (truth_.available() && !scored.empty()) {
    metrics_ = evaluate_odometry(scored, truth_.poses, cps);
    metrics_.control_points_total = truth_.control_points.size();
  }
  double nees_sum = 0.0;
  for (const FrameRow& row : rows_) {
    if (failed_ && row.t > failure_t_) break;
    if (!std::isfinite(row.nees)) continue;
    ++scored_frames_;
    nees_sum += row.nees;
    within_3sigma_ += (row.err.cwiseAbs().array() <= 3.0 * row.sigma.array()).all() ? 1 : 0;
    nees_in_bound_ += row.nees <= kChi2Dof3P95 ? 1 : 0;
  }
  if (scored_frames_ > 0) nees_mean_ = nees_sum / static_cast<double>(scored_frames_);
  double ve_sum = 0.0, ve_sq = 0.0;
  for (const FrameRow& row : rows_) {
    if (failed_ && row.t > failure_t_) break;
    if (std::isfinite(row.doppler_nis)) {
      ++nis_frames_;
      nis_in_bound_ += row.doppler_nis <= kChi2Dof3P95 ? 1 : 0;
    }
    if (!std::isfinite(row.vel_err) || std::string(row.status) == "initialising") continue;
    ++vel_frames_;
    ve_sum += row.vel_err;
    ve_sq += row.vel_err * row.vel_err;
  }
  if (vel_frames_ > 0) {
    vel_err_mean_ = ve_sum / static_cast<double>(vel_frames_);
    vel_err_rms_ = std::sqrt(ve_sq / static_cast<double>(vel_frames_));
  }
}

void RunRecorder::write_frames_csv(const std::string& path) const {
  std::ofstream csv(path);
  csv << "t,s_m,status,reason,tracking,mode,err_x_m,err_y_m,err_z_m,err_m,sigma_x_m,sigma_y_m,"
         "sigma_z_m,sigma_max_m,nees_p,att_err_x_mrad,att_err_y_mrad,att_err_z_mrad,"
         "att_sigma_x_mrad,att_sigma_y_mrad,att_sigma_z_mrad,o_g,s_p,s_r,d_g,dropped_dirs,"
         "weak_rx,weak_ry,weak_rz,"
         "weak_px,weak_py,weak_pz,lambda_1,lambda_2,lambda_3,lambda_4,lambda_5,lambda_6,range_m,"
         "info_weak,valid,echoes,downsampled,offered,matched_first,matched,noise_scale,"
         "iterations,converged,map_written,wheel_used,wheel_chi2,wheel_scale,wheel_scale_sigma,"
         "lever_x_m,lever_y_m,lever_z_m,lever_sigma_x_m,lever_sigma_y_m,lever_sigma_z_m,"
         "speed_mps,vel_err_mps,vel_sigma_max_mps,doppler_used,doppler_nis,radar_matched,"
         "o_v,d_v,camera_used,camera_patches,propagate_ms,prepare_ms,detect_ms,update_ms,map_ms,"
         "frame_ms\n";
  char line[1280];
  for (const FrameRow& r : rows_) {
    std::snprintf(
        line, sizeof(line),
        "%.6f,%.3f,%s,%s,%s,%s,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4g,%.3f,%.3f,%.3f,%.3f,"
        "%.3f,%.3f,%.4g,%.4g,%.4g,%d,%d,"
        "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.3f,%.4g,%zu,%zu,%zu,%d,%d,%"
        "d,%."
        "3f,%d,%d,%d,%d,%.4g,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.4g,%d,"
        "%.4f,%d,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n",
        r.t, r.s, r.status, r.reason, r.tracking, r.mode, r.err.x(), r.err.y(), r.err.z(),
        r.err.norm(), r.sigma.x(), r.sigma.y(), r.sigma.z(), r.sigma_max, r.nees,
        1e3 * r.att_err.x(), 1e3 * r.att_err.y(), 1e3 * r.att_err.z(), 1e3 * r.att_sigma.x(),
        1e3 * r.att_sigma.y(), 1e3 * r.att_sigma.z(), r.o_g, r.s_p, r.s_r, r.d_g, r.dropped,
        r.weak(0), r.weak(1), r.weak(2), r.weak(3), r.weak(4), r.weak(5), r.lambda(0), r.lambda(1),
        r.lambda(2), r.lambda(3), r.lambda(4), r.lambda(5), r.range_m, r.info_weak, r.valid,
        r.echoes, r.downsampled, r.offered, r.matched_first, r.matched, r.noise_scale, r.iterations,
        r.converged, r.map_written, r.wheel_used, r.wheel_chi2, r.wheel_scale, r.wheel_scale_sigma,
        r.lever_arm.x(), r.lever_arm.y(), r.lever_arm.z(), r.lever_arm_sigma.x(),
        r.lever_arm_sigma.y(), r.lever_arm_sigma.z(), r.speed, r.vel_err, r.vel_sigma_max,
        r.doppler_used, r.doppler_nis, r.radar_matched, r.o_v, r.d_v, r.camera_used,
        r.camera_patches, r.timing.propagate_ms, r.timing.prepare_ms, r.timing.detect_ms,
        r.timing.update_ms, r.timing.map_ms, r.timing.total_ms);
    csv << line;
  }
  if (!csv) throw CommandError("writing " + path + " failed");
}

void RunRecorder::write_summary_json(const std::string& path, const std::string& mode,
                                     const std::string& source, double wall_s,
                                     std::size_t map_voxels, std::size_t map_planes,
                                     std::size_t map_points,
                                     const std::string& visual_boundaries_json,
                                     const std::string& geometric_boundaries_json) const {
  const double data_span_s = std::isfinite(first_t_) ? last_t_ - first_t_ : 0.0;
  const double realtime_factor = lio_ms_total_ > 0.0 ? data_span_s / (1e-3 * lio_ms_total_) : 0.0;
  const double wall_realtime_factor = wall_s > 0.0 ? data_span_s / wall_s : 0.0;
  const auto num = [](double v) { return json_number(v); };
  std::ofstream js(path);
  js << "{\n";
  js << "  \"mode\": \"" << mode << "\",\n";
  js << "  \"source\": " << json_string(source) << ",\n";
  js << "  \"failed\": " << (failed_ ? "true" : "false") << ",\n";
  js << "  \"failure_reason\": " << (failed_ ? json_string(failure_reason_) : "null") << ",\n";
  js << "  \"failure_t_s\": " << num(failure_t_) << ",\n";
  js << "  \"failure_s_m\": " << num(truth_.s_at(failure_t_)) << ",\n";
  js << "  \"scored_until_t_s\": " << num(failed_ ? failure_t_ : last_t_) << ",\n";
  js << "  \"ground_truth\": " << (truth_.available() ? "true" : "false") << ",\n";
  std::string members = metrics_json_members(metrics_, "  ");
  members.pop_back();  // the last member's newline: more members follow
  js << members << ",\n";
  js << "  \"consistency\": {\"frames\": " << scored_frames_
     << ", \"within_3sigma_pct\": " << num(percent(within_3sigma_, scored_frames_))
     << ", \"nees_p_mean\": " << num(nees_mean_)
     << ", \"nees_p_within_chi2_95_pct\": " << num(percent(nees_in_bound_, scored_frames_))
     << "},\n";
  js << "  \"velocity\": {\"frames\": " << vel_frames_
     << ", \"err_mean_mps\": " << num(vel_err_mean_) << ", \"err_rms_mps\": " << num(vel_err_rms_)
     << "},\n";
  js << "  \"doppler\": {\"frames_with_nis\": " << nis_frames_
     << ", \"nis_within_chi2_95_pct\": " << num(percent(nis_in_bound_, nis_frames_)) << "},\n";
  js << "  \"tracking\": {\"tracking\": " << n_tracking_ << ", \"degraded\": " << n_degraded_
     << ", \"lost\": " << n_lost_ << ", \"times_lost\": " << times_lost_
     << ", \"map_written\": " << n_map_written_ << "},\n";
  js << "  \"realtime_factor\": " << num(realtime_factor) << ",\n";
  js << "  \"wall_realtime_factor\": " << num(wall_realtime_factor) << ",\n";
  js << "  \"data_duration_s\": " << num(data_span_s) << ",\n";
  js << "  \"lio_time_s\": " << num(1e-3 * lio_ms_total_) << ",\n";
  js << "  \"wall_time_s\": " << num(wall_s) << ",\n";
  js << "  \"frame_ms_median\": " << num(percentile(frame_ms_, 0.5)) << ",\n";
  js << "  \"frame_ms_p99\": " << num(percentile(frame_ms_, 0.99)) << ",\n";
  js << "  \"frame_ms_max\": " << num(percentile(frame_ms_, 1.0)) << ",\n";
  js << "  \"stage_ms_median\": {\"propagate\": " << num(percentile(prop_ms_, 0.5))
     << ", \"prepare\": " << num(percentile(prep_ms_, 0.5))
     << ", \"update\": " << num(percentile(upd_ms_, 0.5))
     << ", \"map\": " << num(percentile(map_ms_, 0.5)) << "},\n";
  js << "  \"matched_median\": " << num(percentile(matched_, 0.5)) << ",\n";
  js << "  \"iterations_median\": " << num(percentile(iters_, 0.5)) << ",\n";
  js << "  \"frames\": " << frames_ << ",\n";
  js << "  \"frames_ok\": " << n_ok_ << ",\n";
  js << "  \"frames_no_update\": " << n_no_update_ << ",\n";
  js << "  \"frames_initialising\": " << n_init_ << ",\n";
  js << "  \"no_update_reasons\": {";
  bool first = true;
  for (std::size_t i = 1; i < by_reason_.size(); ++i) {
    if (by_reason_[i] == 0) continue;
    js << (first ? "" : ", ") << "\"" << to_string(static_cast<LioNoUpdateReason>(i))
       << "\": " << by_reason_[i];
    first = false;
  }
  js << "},\n";
  js << "  \"imu_rejected\": " << imu_rejected_ << ",\n";
  js << "  \"imu_gaps\": " << imu_gaps_ << ",\n";
  js << "  \"map\": {\"root_voxels\": " << map_voxels << ", \"planes\": " << map_planes
     << ", \"points\": " << map_points << "},\n";
  // D_V's on and off against the simulator's true transmittance (switch_score.hpp).
  js << "  \"visual_boundaries\": "
     << (visual_boundaries_json.empty() ? "null" : visual_boundaries_json) << ",\n";
  // D_G's on and off against the ideal geometry's eq. (21) (switch_score.hpp).
  js << "  \"geometric_boundaries\": "
     << (geometric_boundaries_json.empty() ? "null" : geometric_boundaries_json) << ",\n";
  // The stretches in one mode (each ends where the next begins), over the whole run.
  js << "  \"switches\": [";
  const std::vector<ModeInterval> intervals = mode_intervals(figure_run(mode, source, 0.4).frames);
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const ModeInterval& m = intervals[i];
    js << (i == 0 ? "\n" : ",\n") << "    {\"mode\": " << json_string(m.mode)
       << ", \"t_start\": " << num(m.t_start) << ", \"t_end\": " << num(m.t_end)
       << ", \"s_start\": " << num(m.s_start) << ", \"s_end\": " << num(m.s_end)
       << ", \"frames\": " << m.frames << "}";
  }
  js << (intervals.empty() ? "]\n" : "\n  ]\n");
  js << "}\n";
  if (!js) throw CommandError("writing " + path + " failed");
}

FigureRun RunRecorder::figure_run(const std::string& mode, const std::string& source,
                                  double o_v_threshold) const {
  FigureRun run;
  run.mode = mode;
  run.source = source;
  run.failed = failed_;
  run.failure_t = failure_t_;
  run.failure_reason = failure_reason_;
  run.avg_err_m = metrics_.control_points_used > 0 ? metrics_.avg_err_m
                                                   : std::numeric_limits<double>::quiet_NaN();
  run.o_v_threshold = o_v_threshold;
  run.frames.reserve(rows_.size());
  for (const FrameRow& r : rows_) {
    FigureFrame f;
    f.t = r.t;
    f.s = r.s;
    f.p = r.p;
    f.p_true = r.p - r.err;  // NaN without ground truth
    f.mode = r.mode;
    f.tracking = r.tracking;
    f.o_g = r.o_g;
    f.o_g_threshold = r.o_g_threshold;
    f.o_v = r.o_v;
    f.d_g = r.d_g;
    f.d_v = r.d_v_policy;
    run.frames.push_back(std::move(f));
  }
  return run;
}

RunScores RunRecorder::scores() const {
  RunScores s;
  s.failed = failed_;
  s.failure_reason = failure_reason_;
  s.failure_t_s = failure_t_;
  s.failure_s_m = truth_.s_at(failure_t_);
  s.ground_truth = truth_.available();
  s.metrics = metrics_;
  s.within_3sigma_pct = percent(within_3sigma_, scored_frames_);
  s.nees_mean = nees_mean_;
  s.vel_err_mean_mps = vel_err_mean_;
  s.frame_ms_median = percentile(frame_ms_, 0.5);
  s.frame_ms_p99 = percentile(frame_ms_, 0.99);
  const double data_span_s = std::isfinite(first_t_) ? last_t_ - first_t_ : 0.0;
  s.realtime_factor = lio_ms_total_ > 0.0 ? data_span_s / (1e-3 * lio_ms_total_) : 0.0;
  s.frames = frames_;
  return s;
}

void RunRecorder::print(const std::string& mode, const std::string& source, const std::string& out,
                        bool simulated, double wall_s) const {
  const double data_span_s = std::isfinite(first_t_) ? last_t_ - first_t_ : 0.0;
  std::printf("source          %s\n", source.c_str());
  if (failed_) {
    std::printf("mode            %s  FAILED at t = %.1f s, s = %.1f m: %s\n", mode.c_str(),
                failure_t_, truth_.s_at(failure_t_), failure_reason_.c_str());
  } else {
    std::printf("mode            %s  (completed)\n", mode.c_str());
  }
  std::printf("frames          %zu (%zu updated, %zu without update, %zu initialising)\n", frames_,
              n_ok_, n_no_update_, n_init_);
  std::printf("health          %zu tracking, %zu degraded, %zu lost (lost %d times)\n", n_tracking_,
              n_degraded_, n_lost_, times_lost_);
  if (lidar_points_ > 0) {
    std::printf("LiDAR echoes    %zu dropped (%.2f %% of the filtered points)", echoes_,
                100.0 * static_cast<double>(echoes_) / static_cast<double>(lidar_points_));
    if (echo_skipped_ > 0)
      std::printf("; %zu scans not in track order, left unfiltered", echo_skipped_);
    std::printf("\n");
  }
  if (truth_.available()) {
    const char* scope = failed_ ? " (up to the failure)" : "";
    std::printf("distance        %.2f m%s\n", metrics_.distance_m, scope);
    std::printf("AvgErr          %.3f m over %zu/%zu control points (max %.3f m)%s\n",
                metrics_.avg_err_m, metrics_.control_points_used, metrics_.control_points_total,
                metrics_.max_err_m, scope);
    std::printf("ATE RMSE        %.3f m (SE(3)-aligned)%s\n", metrics_.ate_rmse_m, scope);
    std::printf("drift           %.3f %% (final error %.3f m)%s\n", metrics_.drift_pct,
                metrics_.final_err_m, scope);
    std::printf(
        "consistency     error within 3 sigma on %.1f %% of %zu frames, NEES mean %.2f "
        "(3 if consistent), %.1f %% below chi2(3, 95%%)\n",
        percent(within_3sigma_, scored_frames_), scored_frames_, nees_mean_,
        percent(nees_in_bound_, scored_frames_));
    std::printf("velocity error  mean %.3f m/s, RMS %.3f m/s over %zu frames%s\n", vel_err_mean_,
                vel_err_rms_, vel_frames_, failed_ ? " (up to the failure)" : "");
  } else {
    std::printf("ground truth    none beside the bag: no error figures\n");
  }
  if (nis_frames_ > 0) {
    std::printf("doppler NIS     %.1f %% of %zu frames below chi2(3, 95%%)\n",
                percent(nis_in_bound_, nis_frames_), nis_frames_);
  }
  const double rtf = lio_ms_total_ > 0.0 ? data_span_s / (1e-3 * lio_ms_total_) : 0.0;
  std::printf("realtime factor %.1f x (odometry only), %.1f x (wall, with %s)\n", rtf,
              wall_s > 0.0 ? data_span_s / wall_s : 0.0, simulated ? "simulation" : "bag reading");
  std::printf("frame time      median %.2f ms, p99 %.2f ms\n", percentile(frame_ms_, 0.5),
              percentile(frame_ms_, 0.99));
  std::printf("outputs         %s/{trajectory.tum, map.pcd, frames.csv, summary.json%s}\n",
              out.c_str(), simulated ? ", ground_truth.tum" : "");
}

}  // namespace fire_livwo::app
