#pragma once
/// @file The radar Doppler channel of the odometry (paper §V-A-2, eqs. (7)–(8)): every radar scan
/// of the frame at its own stamp (the pose track supplies the motion to the frame end), its static
/// points — the ego velocity's RANSAC inliers — as one Doppler row each (DopplerFactor), gated
///   per scan:  the ego velocity against the predicted radar velocity, d² = eᵀ(J P Jᵀ + Σ_ego)⁻¹e
///              (3 DoF; d² is the scan's NIS, reported as ChannelReport::chi2), and
///   per point: |h − d| ≤ k·√(σ_d² + σ_h²) at the predicted state;
/// a zero-velocity scan enters as one 3-DoF measurement v_R = 0 (RadarVelocityFactor with the
/// estimator's σ_zero): a radar at rest reports every Doppler in the zero bin, and rows from
/// quantised zeros are not independent.
///
/// σ_d is the configured floor, or the scan's inlier residual σ̂ when larger
/// (`doppler_sigma_from_residuals`), grown by 1/√w with the policy's weight.
///
/// Not geometric: its rows never enter the detector's O_G (paper §V-C-2) and it writes nothing
/// into the map (the radar point-to-plane channel does, radar_point_channel.hpp). It runs in the
/// velocity stage, after the geometric channels (odometry.hpp).

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/factors/doppler_factor.hpp>
#include <fire_livwo/fusion/channel.hpp>
#include <fire_livwo/fusion/radar_frame_processor.hpp>
#include <fire_livwo/fusion/stage_timer.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

namespace fire_livwo {

/// What the Doppler channel did over a run.
struct DopplerChannelStats {
  std::size_t scans_used = 0;          ///< scans that entered an update
  std::size_t zero_velocity_used = 0;  ///< ... of them as a zero-velocity measurement
  std::size_t scans_gated = 0;         ///< scans dropped by the ego-velocity gate
  std::size_t gate_resets = 0;         ///< gated scans taken after gate_reset_scans in a row
  std::size_t scans_without_ego = 0;   ///< scans without a usable ego velocity (skipped)
  std::size_t points_used = 0;         ///< Doppler rows that entered updates
  std::size_t points_gated = 0;        ///< static points dropped by the per-point gate
};

/// The Doppler channel over states holding (R_G_I, v_G, b_g); see the file comment.
template <class State>
class DopplerChannel {
 public:
  static constexpr ChannelKind kKind = ChannelKind::kDoppler;
  static constexpr UpdateStage kStage = UpdateStage::kVelocity;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using RowJ = Eigen::Matrix<double, 3, State::kDof>;

  /// @param front_end  the frame's radar front end, shared with the radar point channel
  /// @param mounting   T_I_R from the calibration
  DopplerChannel(std::shared_ptr<RadarFrameProcessor> front_end, const RadarMounting& mounting)
      : fe_(checked(std::move(front_end))), mount_(checked(mounting)) {}

  /// "doppler".
  const char* name() const { return "doppler"; }
  /// The configuration in use (the front end's).
  const RadarChannelConfig& config() const { return fe_->config(); }
  /// Counts over the run.
  const DopplerChannelStats& stats() const { return stats_; }
  /// The shared front end (its counts).
  const RadarFrameProcessor& front_end() const { return *fe_; }
  /// The mounting.
  const RadarMounting& mounting() const { return mount_; }

  /// Processes the frame's radar scans, gates them at the predicted state and keeps the rows.
  /// Returns false when the frame holds no radar scan.
  bool prepare(const ChannelContext<State>& ctx, ChannelReport& report) {
    ScopedStageTimer timer(report.prepare_ms);
    report.kind = kKind;
    report.weight = weight_;
    report.chi2 = std::numeric_limits<double>::quiet_NaN();
    report.offered = 0;
    report.matched_first = 0;
    points_.clear();
    zero_.clear();
    used_ = false;
    last_nis_.clear();
    const std::vector<ProcessedRadarScan>& scans = fe_->process(*ctx.frame, *ctx.track);
    if (scans.empty()) return false;
    report.has_data = true;
    if (!(weight_ > 0.0)) return true;
    const RadarChannelConfig& c = config();
    const double inv_sqrt_w = 1.0 / std::sqrt(weight_);
    const State& x = *ctx.x;
    double worst = std::numeric_limits<double>::quiet_NaN();
    for (const ProcessedRadarScan& s : scans) {
      const EgoVelocityResult& ego = s.output.ego;
      if (!ego.usable()) {
        ++stats_.scans_without_ego;
        continue;
      }
      report.offered += static_cast<int>(ego.inliers);
      const RadarVelocityRows pred = radar_velocity_linearize(
          x.template get<nav::R_G_I>(), x.template get<nav::v_G>(), x.template get<nav::b_g>(),
          mount_.R_I_R, mount_.p_I_R, s.timing);
      RowJ J = RowJ::Zero();
      J.template middleCols<3>(State::template offset<nav::R_G_I>()) = pred.d_theta;
      J.template middleCols<3>(State::template offset<nav::v_G>()) = pred.d_v;
      J.template middleCols<3>(State::template offset<nav::b_g>()) = pred.d_bg;
      const Mat3d JPJ = ctx.P != nullptr ? Mat3d(J * (*ctx.P) * J.transpose()) : Mat3d::Zero();
      const Vec3d e = ego.v_R - pred.v_R;
      // The ego velocity's covariance at the σ_d the rows will use (its LS covariance is
      // σ̂²(HᵀH)⁻¹: rescaled to σ_d², it is the rows' own information — gate and update agree).
      const double sigma_d = row_sigma(ego, c) * inv_sqrt_w;
      const Mat3d cov_ego = ego.zero_velocity() || !(ego.residual_sigma_mps > 0.0)
                                ? Mat3d(ego.cov / weight_)
                                : Mat3d(ego.cov * (sigma_d * sigma_d) /
                                        (ego.residual_sigma_mps * ego.residual_sigma_mps));
      const Eigen::LDLT<Mat3d> ldlt(JPJ + cov_ego);
      const double d2 = e.dot(ldlt.solve(e));
      last_nis_.push_back(ScanNis{s.t, d2, ego.zero_velocity()});
      if (!(d2 <= worst)) worst = d2;  // the largest (NaN-safe)
      const bool gated = !std::isfinite(d2) || d2 > c.scan_gate_chi2;
      if (gated) {
        // Gate lock-out: when every scan disagrees for a while, the prediction is what is wrong
        // (a velocity that drifted while the radar was gated): take the scan anyway.
        if (!(c.gate_reset_scans > 0 && gated_in_row_ >= c.gate_reset_scans && std::isfinite(d2))) {
          ++stats_.scans_gated;
          ++gated_in_row_;
          continue;
        }
        ++stats_.gate_resets;
      }
      gated_in_row_ = 0;
      if (ego.zero_velocity()) {
        zero_.emplace_back(Vec3d::Zero(), ego.cov / weight_, mount_.R_I_R, mount_.p_I_R, s.timing);
        ++stats_.zero_velocity_used;
        ++stats_.scans_used;
        report.matched_first += 1;
        continue;
      }
      // A scan taken by the lock-out reset skips the point gate too (it would drop every point
      // for the same reason); its RANSAC inliers are the static points.
      add_points(s, pred.v_R, JPJ, c, inv_sqrt_w, !gated, report);
    }
    report.chi2 = worst;
    report.suppressed = points_.empty() && zero_.empty();
    return true;
  }

  /// Weight from the mode policy (0 switches the channel off); σ grows as 1/√w.
  void set_weight(double w) { weight_ = w; }
  /// Current weight.
  double weight() const { return weight_; }

  /// Measurement model of IteratedEskf::update(): the kept rows linearised at iterate x.
  void accumulate(const State& x, int /*iteration*/, InformationAccumulator<State>& acc) {
    if (!(weight_ > 0.0)) return;
    for (const DopplerMeasurement& m : points_) {
      used_ = acc.add(DopplerFactor(m, mount_.R_I_R), x) || used_;
    }
    for (const RadarVelocityFactor& f : zero_) used_ = acc.add(f, x) || used_;
  }

  /// After the update: the final count.
  void finish(const State& /*x*/, ChannelReport& report) {
    report.matched = used_ ? static_cast<int>(points_.size() + zero_.size()) : 0;
    if (used_) stats_.points_used += points_.size();
  }

  /// True when the channel added rows to the last update.
  bool contributed() const { return used_; }
  /// Never: a scan that contradicts the prediction is gated in prepare().
  bool inconsistent() const { return false; }
  /// No geometric information.
  const Matrix6& prior_information() const { return zero_info_; }
  /// Writes nothing into the map.
  std::size_t insert(VoxelMap& /*map*/, const State& /*x*/, const Matrix6& /*P_pose*/) { return 0; }

  /// One scan's NIS at the predicted state (for the consistency checks of a run).
  struct ScanNis {
    double t = 0.0;              ///< scan stamp [s]
    double nis = 0.0;            ///< d² of its ego velocity (3 DoF)
    bool zero_velocity = false;  ///< standing still
  };
  /// The NIS of every scan of the last frame with a usable ego velocity.
  const std::vector<ScanNis>& last_nis() const { return last_nis_; }

 private:
  static std::shared_ptr<RadarFrameProcessor> checked(std::shared_ptr<RadarFrameProcessor> p) {
    if (p == nullptr) throw std::invalid_argument("DopplerChannel: no radar front end");
    return p;
  }
  static const RadarMounting& checked(const RadarMounting& m) {
    detail::require(m.R_I_R.allFinite() && m.p_I_R.allFinite(), "RadarMounting", "R_I_R/p_I_R",
                    "non-finite", "must be finite");
    return m;
  }

  // σ_d of a scan's rows before the weight: the floor, or the inliers' σ̂ when larger.
  static double row_sigma(const EgoVelocityResult& ego, const RadarChannelConfig& c) {
    return std::max(c.doppler_sigma_mps,
                    c.doppler_sigma_from_residuals ? ego.residual_sigma_mps : 0.0);
  }

  // The scan's static points that pass the point gate, evenly thinned to max_doppler_points.
  void add_points(const ProcessedRadarScan& s, const Vec3d& v_pred, const Mat3d& JPJ,
                  const RadarChannelConfig& c, double inv_sqrt_w, bool point_gate,
                  ChannelReport& report) {
    const EgoVelocityResult& ego = s.output.ego;
    const std::vector<RadarPoint>& pts = s.output.scan.points;
    const double sigma = row_sigma(ego, c) * inv_sqrt_w;
    const std::size_t n = ego.inliers;
    const std::size_t cap =
        c.max_doppler_points > 0 ? static_cast<std::size_t>(c.max_doppler_points) : n;
    const double stride = n > cap ? static_cast<double>(n) / static_cast<double>(cap) : 1.0;
    double next = 0.0;
    std::size_t k = 0;  // inlier index
    std::size_t used_here = 0;
    for (std::size_t i = 0; i < pts.size() && i < ego.inlier.size(); ++i) {
      if (!ego.inlier[i]) continue;
      const std::size_t idx = k++;
      if (static_cast<double>(idx) < next) continue;
      next += stride;
      const Vec3d p = pts[i].p_R.cast<double>();
      const double r = p.norm();
      if (!(r > 0.0) || !std::isfinite(pts[i].doppler)) continue;
      DopplerMeasurement m;
      m.u_R = p / r;
      m.range_rate_mps = pts[i].doppler;
      m.sigma_mps = sigma;
      m.p_I_R = mount_.p_I_R;
      m.timing = s.timing;
      // Predicted range rate and its variance: h = −uᵀ v_R, σ_h² = uᵀ (J P Jᵀ) u.
      const double h = -m.u_R.dot(v_pred);
      const double var_h = m.u_R.dot(JPJ * m.u_R);
      DopplerGateConfig gate;
      gate.max_normalized_innovation = c.doppler_point_gate;
      if (point_gate && !doppler_point_passes(h, m.range_rate_mps, sigma, var_h, gate)) {
        ++stats_.points_gated;
        continue;
      }
      points_.push_back(m);
      ++used_here;
    }
    if (used_here > 0) ++stats_.scans_used;
    report.matched_first += static_cast<int>(used_here);
  }

  std::shared_ptr<RadarFrameProcessor> fe_;
  RadarMounting mount_;
  std::vector<DopplerMeasurement> points_;
  std::vector<RadarVelocityFactor> zero_;
  std::vector<ScanNis> last_nis_;
  double weight_ = 0.0;
  bool used_ = false;
  int gated_in_row_ = 0;  // consecutive scans the gate dropped
  DopplerChannelStats stats_;
  Matrix6 zero_info_ = Matrix6::Zero();
};

}  // namespace fire_livwo
