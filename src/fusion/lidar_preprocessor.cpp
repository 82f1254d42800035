// LiDAR preprocessing (see lidar_preprocessor.hpp).
#include <fire_livwo/fusion/lidar_preprocessor.hpp>

#include <fire_livwo/core/undistortion.hpp>
#include <fire_livwo/fusion/echo_verdict_cache.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fire_livwo {

LidarPreprocessor::LidarPreprocessor(const LidarChannelConfig& config, const Pose& T_I_L)
    : config_(config),
      T_I_L_(T_I_L),
      downsampler_(config.downsample_voxel_m),
      echo_filter_(config.echo_filter, config.noise) {
  if (config_.shared_echo_verdicts &&
      !config_.shared_echo_verdicts->serves(config_.echo_filter, config_.noise)) {
    throw std::invalid_argument(
        "LidarChannelConfig: shared_echo_verdicts was made for another echo_filter / noise "
        "configuration than this channel's");
  }
}

void LidarPreprocessor::filter_echoes(LidarPointCounts& counts) {
  EchoVerdictCache* shared =
      config_.echo_filter.enabled ? config_.shared_echo_verdicts.get() : nullptr;
  if (shared == nullptr) {
    counts.dropped_echo = echo_filter_.apply(raw_L_, rings_, echo_keep_);
    counts.echo_filter_skipped = echo_filter_.skipped();
    return;
  }
  const std::uint64_t key = EchoVerdictCache::fingerprint(raw_L_, rings_);
  std::shared_ptr<const EchoVerdict> v = shared->find(key);
  if (!v || v->keep.size() != raw_L_.size()) {
    auto mine = std::make_shared<EchoVerdict>();
    mine->echoes = echo_filter_.apply(raw_L_, rings_, mine->keep);
    mine->skipped = echo_filter_.skipped();
    shared->insert(key, mine);
    v = std::move(mine);
  }
  echo_keep_ = v->keep;
  counts.dropped_echo = v->echoes;
  counts.echo_filter_skipped = v->skipped;
}

void LidarPreprocessor::filter(const LidarScan& scan, LidarPointCounts& counts) {
  raw_L_.clear();
  rings_.clear();
  point_times_.clear();
  counts.points_in = scan.points.size();
  const double min_r2 = config_.min_range_m * config_.min_range_m;
  const double max_r2 = config_.max_range_m * config_.max_range_m;
  const auto min_intensity = static_cast<float>(config_.min_intensity);
  for (const LidarPoint& lp : scan.points) {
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
    raw_L_.push_back(p);
    rings_.push_back(lp.ring);
    point_times_.push_back(scan.t + static_cast<double>(lp.time_offset));
  }
  filter_echoes(counts);
  if (counts.dropped_echo > 0) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < raw_L_.size(); ++i) {
      if (echo_keep_[i] == 0) continue;
      raw_L_[out] = raw_L_[i];
      point_times_[out] = point_times_[i];
      ++out;
    }
    raw_L_.resize(out);
    point_times_.resize(out);
  }
  counts.valid = raw_L_.size();
}

void LidarPreprocessor::undistort_and_sample(const PoseTrack& track, double t_end,
                                             LidarPointCounts& counts) {
  points_L_.resize(raw_L_.size());
  {
    Undistorter undistort(track, t_end, T_I_L_);
    for (std::size_t i = 0; i < points_L_.size(); ++i) {
      points_L_[i] = undistort(raw_L_[i], point_times_[i]);
    }
  }
  downsampler_.apply(points_L_, keep_);
  points_ds_L_.clear();
  for (const std::size_t i : keep_) points_ds_L_.push_back(points_L_[i]);
  counts.downsampled = points_ds_L_.size();

  // The update subset: evenly spread over the (acquisition-ordered) survivors. The noise model is
  // evaluated on the raw measured point (its range and bearing); the undistortion rotation over
  // one sweep (< 0.02 rad at 0.2 rad/s) is below what the covariance model resolves.
  const std::size_t n = points_ds_L_.size();
  const auto cap = static_cast<std::size_t>(config_.max_update_points);
  const std::size_t m = std::min(n, cap);
  update_p_I_.resize(m);
  update_cov_I_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t j = n == m ? k : k * n / m;
    update_p_I_[k] = T_I_L_ * points_ds_L_[j];
    update_cov_I_[k] = T_I_L_.R * config_.noise.covariance(raw_L_[keep_[j]]) * T_I_L_.R.transpose();
  }
  counts.update_points = m;
}

}  // namespace fire_livwo
