// LiDAR-inertial odometry (see lio_odometry.hpp).
#include <fire_livwo/fusion/lio_odometry.hpp>

#include <fire_livwo/core/undistortion.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>

namespace fire_livwo {
namespace {

const LioConfig& validated(const LioConfig& c) {
  c.validate();
  return c;
}

double yaw_of(const Mat3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

double LioOdometry::cpu_ms() {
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

LioOdometry::LioOdometry(const LioConfig& config, const Pose& T_I_L)
    : config_(validated(config)),
      T_I_L_(T_I_L),
      initializer_(config.initializer),
      propagator_(ImuProcessModel(config.imu_noise), config.imu_max_gap_s),
      map_(config.map),
      downsampler_(config.downsample_voxel_m),
      lidar_model_(map_, config.min_matched_points, config.residual_variance_floor_m2) {
  if (!T_I_L.R.allFinite() || !T_I_L.p.allFinite()) {
    throw std::invalid_argument("LioOdometry: the LiDAR extrinsic T_I_L is not finite");
  }
}

void LioOdometry::set_initial_pose(const Pose& T_G_I) {
  if (!T_G_I.R.allFinite() || !T_G_I.p.allFinite()) {
    throw std::invalid_argument("LioOdometry::set_initial_pose: the pose is not finite");
  }
  initial_pose_ = T_G_I;
}

void LioOdometry::initialise_filter() {
  const ImuInitialization& init = initializer_.result();
  NavState x = init.state();
  if (initial_pose_) {
    x.get<nav::p_G_I>() = initial_pose_->p;
    // Roll and pitch from gravity, yaw from the given pose ...
    const Mat3d& R_tilt = init.R_G_I;
    const double dyaw = yaw_of(initial_pose_->R) - yaw_of(R_tilt);
    x.get<nav::R_G_I>() = so3::Exp(Vec3d(0.0, 0.0, dyaw)) * R_tilt;
    if (config_.use_initial_tilt) {
      // ... or the whole given attitude, the static specific-force residual being the bias:
      // at rest a_m = R_G_Iᵀ·(−g_G) + b_a, and the mean a_m points along R_tiltᵀ·z.
      const Vec3d acc_mean = R_tilt.transpose() * Vec3d::UnitZ() * init.measured_gravity_m_s2;
      const Vec3d b_a = acc_mean + initial_pose_->R.transpose() * init.gravity_G;
      if (b_a.norm() <= config_.max_initial_acc_bias_m_s2) {
        x.get<nav::R_G_I>() = initial_pose_->R;
        x.get<nav::b_a>() = b_a;
      }
    }
  }
  const LioInitialSigmas& s = config_.initial;
  Filter::Covariance P = Filter::Covariance::Zero();
  const auto set = [&P](int offset, double sigma) {
    P.block<3, 3>(offset, offset) = Mat3d::Identity() * sigma * sigma;
  };
  set(NavState::offset<nav::R_G_I>(), s.attitude_rad);
  set(NavState::offset<nav::p_G_I>(), s.position_m);
  set(NavState::offset<nav::v_G>(), s.velocity_mps);
  set(NavState::offset<nav::b_g>(), s.gyro_bias_rad_s);
  set(NavState::offset<nav::b_a>(), s.acc_bias_m_s2);
  set(NavState::offset<nav::g_G>(), s.gravity_m_s2);
  filter_ = std::make_unique<Filter>(x, P);
  acc_scale_ = init.acc_unit_scale;
}

void LioOdometry::feed_imu(const LioFrame& frame, LioFrameResult& result) {
  for (const ImuSample& s : frame.imu) {
    if (!initialised()) {
      const int skipped = initializer_.skipped_samples();
      const ImuInitStatus st = initializer_.add(s);
      result.imu_rejected += initializer_.skipped_samples() - skipped;
      if (st == ImuInitStatus::kReady) {
        initialise_filter();
        ImuSample scaled = s;
        scaled.acc *= acc_scale_;
        propagator_.reset(initializer_.result().t, scaled);
      }
      continue;
    }
    ImuSample scaled = s;
    scaled.acc *= acc_scale_;
    if (!propagator_.add(scaled)) ++result.imu_rejected;
  }
}

void LioOdometry::fill_state(LioFrameResult& result) const {
  const NavState& x = filter_->state();
  result.t = propagator_.time();
  result.state = x;
  result.covariance = filter_->covariance();
  result.T_G_I = Pose{x.get<nav::R_G_I>(), x.get<nav::p_G_I>()};
}

bool LioOdometry::begin_frame(const LioFrame& frame, LioFrameResult& result) {
  ++frames_;
  feed_imu(frame, result);
  LioPointCounts& counts = result.counts;
  counts.points_in = frame.scan.points.size();
  if (!initialised()) {
    result.status = LioStatus::kInitialising;
    return false;
  }
  fill_state(result);
  // Scans that began inside the static window are part of the initialisation.
  if (!map_built_ && !(frame.scan.t >= initializer_.result().t)) {
    result.status = LioStatus::kInitialising;
    return false;
  }
  result.status = LioStatus::kNoUpdate;
  if (!std::isfinite(frame.t_end) || !(frame.t_end > propagator_.time())) {
    result.reason = LioNoUpdateReason::kStampBackwards;
    return false;
  }
  if (!frame.imu_covers_end) {
    result.reason = LioNoUpdateReason::kImuMissing;
    return false;
  }

  // Point filters (before propagation: cheap, and they decide whether the scan is usable).
  const double tu = cpu_ms();
  points_L_.clear();
  point_times_.clear();
  const double min_r2 = config_.min_range_m * config_.min_range_m;
  const double max_r2 = config_.max_range_m * config_.max_range_m;
  const auto min_intensity = static_cast<float>(config_.min_intensity);
  for (const LidarPoint& lp : frame.scan.points) {
    const Eigen::Vector3d p = lp.p_L.cast<double>();
    if (!p.allFinite() || !std::isfinite(lp.time_offset) || lp.time_offset < 0.0f) {
      ++counts.dropped_non_finite;
      continue;
    }
    const double r2 = p.squaredNorm();
    if (!(r2 >= min_r2) || r2 == 0.0 || r2 > max_r2) {
      ++counts.dropped_range;
      continue;
    }
    if (lp.intensity < min_intensity) {
      ++counts.dropped_intensity;
      continue;
    }
    points_L_.push_back(p);
    point_times_.push_back(frame.scan.t + static_cast<double>(lp.time_offset));
  }
  counts.valid = points_L_.size();
  const double filter_ms = cpu_ms() - tu;

  // Forward propagation to the scan end (eq. (1)), recording the track for undistortion.
  const double tp = cpu_ms();
  result.propagation = propagator_.propagate_to(*filter_, frame.t_end, &track_);
  result.imu_gap = result.propagation.gap_exceeded;
  result.timing.propagate_ms = cpu_ms() - tp;
  fill_state(result);
  if (result.propagation.steps == 0 && result.propagation.failed_steps > 0) {
    result.reason = LioNoUpdateReason::kPropagationFailed;
    return false;
  }
  if (counts.valid == 0) {
    result.reason = LioNoUpdateReason::kEmptyScan;
    return false;
  }
  if (counts.valid < static_cast<std::size_t>(config_.min_scan_points)) {
    result.reason = LioNoUpdateReason::kTooSparse;
    return false;
  }

  // Backward propagation: every point into L at the scan end.
  const double tb = cpu_ms();
  {
    Undistorter undistort(track_, frame.t_end, T_I_L_);
    for (std::size_t i = 0; i < points_L_.size(); ++i) {
      points_L_[i] = undistort(points_L_[i], point_times_[i]);
    }
  }
  result.timing.undistort_ms = filter_ms + cpu_ms() - tb;

  const double td = cpu_ms();
  downsampler_.apply(points_L_, keep_);
  points_ds_L_.clear();
  for (const std::size_t i : keep_) points_ds_L_.push_back(points_L_[i]);
  counts.downsampled = points_ds_L_.size();

  // The update subset: evenly spread over the (acquisition-ordered) survivors.
  const std::size_t n = points_ds_L_.size();
  const auto cap = static_cast<std::size_t>(config_.max_update_points);
  const std::size_t m = std::min(n, cap);
  update_p_I_.resize(m);
  update_cov_I_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const Eigen::Vector3d& p_L = points_ds_L_[n == m ? k : k * n / m];
    update_p_I_[k] = T_I_L_ * p_L;
    update_cov_I_[k] = T_I_L_.R * config_.lidar_noise.covariance(p_L) * T_I_L_.R.transpose();
  }
  counts.update_points = m;
  result.timing.downsample_ms = cpu_ms() - td;

  if (!map_built_) {  // the first frame builds the map at the start pose
    const double tm = cpu_ms();
    insert_into_map(result);
    map_built_ = true;
    result.status = LioStatus::kMapInitialised;
    result.timing.map_ms = cpu_ms() - tm;
    return false;
  }
  lidar_model_.set_points(update_p_I_, update_cov_I_, filter_->covariance().topLeftCorner<6, 6>());
  return true;
}

void LioOdometry::end_frame(const UpdateResult<NavState::kDof>& u, LioFrameResult& result) {
  result.update = u;
  result.counts.matched = lidar_model_.matched();
  if (u.updated) {
    result.status = LioStatus::kOk;
    result.reason = LioNoUpdateReason::kNone;
  } else {
    result.status = LioStatus::kNoUpdate;
    result.reason =
        u.solver_failed ? LioNoUpdateReason::kSolverFailed : LioNoUpdateReason::kTooFewMatches;
  }
  fill_state(result);
  // Too few matches usually means new territory: insert at the predicted pose so the map can
  // grow there (FAST-LIO2 does the same); a failed solve inserts nothing.
  if (result.reason == LioNoUpdateReason::kSolverFailed) return;
  const double tm = cpu_ms();
  insert_into_map(result);
  result.timing.map_ms = cpu_ms() - tm;
}

void LioOdometry::insert_into_map(LioFrameResult& result) {
  const NavState& x = filter_->state();
  ScanPose pose;
  pose.R_G_I = x.get<nav::R_G_I>();
  pose.p_G_I = x.get<nav::p_G_I>();
  pose.cov_pose = filter_->covariance().topLeftCorner<6, 6>();
  pose.R_I_S = T_I_L_.R;
  pose.p_I_S = T_I_L_.p;
  const InsertResult ins = map_.insert_scan(points_ds_L_, config_.lidar_noise, pose);
  result.counts.map_inserted = ins.inserted;
  map_.update_local_map(pose.p_G_I);
}

}  // namespace fire_livwo
