// The radar front end on the real TI mmWave radar + IMU bag (../shared/data/real/
// ti_mmwave_radar_imu, christopherdoer/reve): trigger stamps, zero velocity while the IMU says the
// platform is at rest (and only lever-arm motion when it turns in place), forward motion while
// moving, and velocity changes that the integrated IMU predicts.
#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/io/radar_config_io.hpp>
#include <fire_livwo/radar/radar_front_end.hpp>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <variant>
#include <vector>

#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

const std::string kDir = std::string(FIRE_LIVWO_SHARED_DIR) + "/data/real/ti_mmwave_radar_imu";
const std::string kBag = kDir + "/demo_ti_mmwave_rospkg_format.bag";
const std::string kConfig =
    std::string(FIRE_LIVWO_SOURCE_DIR) + "/config/radar/ti_mmwave_rospkg.yaml";

struct ScanResult {
  double t = 0.0;
  EgoVelocityResult ego;
  std::size_t points = 0;
};

struct RealRun {
  std::vector<ScanResult> scans;
  std::vector<ImuSample> imu;
  RadarBagReport report;
  double seconds = 0.0;  // front end only
};

const RealRun& real_run() {
  static const RealRun run = [] {
    RealRun r;
    const RadarConfig cfg = load_radar_config(kConfig);
    RadarBagReader reader(kBag, cfg.bag);
    RadarFrontEnd fe(cfg.fields, cfg.filter, cfg.ego_velocity);
    RadarBagItem item;
    RadarFrontEndOutput out;
    while (reader.next(item)) {
      if (auto* imu = std::get_if<ImuSample>(&item)) {
        r.imu.push_back(*imu);
        continue;
      }
      const auto& cloud = std::get<PointCloudMessage>(item);
      const auto t0 = std::chrono::steady_clock::now();
      fe.process(cloud, out);
      r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.scans.push_back({cloud.t, out.ego, out.scan.points.size()});
    }
    r.report = reader.report();
    return r;
  }();
  return run;
}

/// The IMU's verdict at time t: at rest when, within ±0.25 s, the gyro norm stays below
/// 0.03 rad/s and the specific-force norm varies by less than 0.3 m/s². (Rotation alone does not
/// move the radar: the converse does not hold, see below.)
bool imu_at_rest(const std::vector<ImuSample>& imu, double t) {
  double max_gyro = 0.0, lo = 1e9, hi = -1e9;
  int n = 0;
  for (const auto& s : imu) {
    if (std::abs(s.t - t) > 0.25) continue;
    ++n;
    max_gyro = std::max(max_gyro, s.gyro.norm());
    lo = std::min(lo, s.acc.norm());
    hi = std::max(hi, s.acc.norm());
  }
  return n > 10 && max_gyro < 0.03 && hi - lo < 0.3;
}

/// The published radar → IMU rotation (calib_ti_mmwave_rospkg.yaml: q_b_r, Hamilton x, y, z, w).
Eigen::Matrix3d R_I_R_published() {
  return Eigen::Quaterniond(-0.0746967504749, 0.923218461092, 0.375992995522, -0.0267831268675)
      .normalized()
      .toRotationMatrix();
}
/// The TI driver publishes its cloud with x forward (y left); the TI sensor's own frame has y
/// forward (x right): p_native = Rz(+90°)·p_cloud. The published rotation fits the IMU data only
/// for the sensor's own frame (see ConsecutiveVelocitiesAgreeWithTheIntegratedImu).
Eigen::Matrix3d R_I_R_cloud() {
  return R_I_R_published() *
         Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
/// The radar origin in the IMU frame (calib_ti_mmwave_rospkg.yaml: l_b_r) [m].
const Eigen::Vector3d kP_I_R(0.03, 0.03, -0.06);

#define SKIP_WITHOUT_BAG() \
  if (!std::filesystem::exists(kBag)) GTEST_SKIP() << "no " << kBag

TEST(RadarRealBag, EveryScanIsStampedFromItsTrigger) {
  SKIP_WITHOUT_BAG();
  const RealRun& r = real_run();
  EXPECT_EQ(r.report.clouds, 412u);
  EXPECT_EQ(r.report.skipped_no_stamp, 0u);
  EXPECT_EQ(r.report.skipped_malformed, 0u);
  EXPECT_EQ(r.imu.size(), 8270u);
  ASSERT_EQ(r.scans.size(), 412u);
  // Stamps in the IMU's clock, increasing at ~10 Hz over the 40 s of IMU data.
  for (std::size_t i = 1; i < r.scans.size(); ++i) {
    const double dt = r.scans[i].t - r.scans[i - 1].t;
    EXPECT_GT(dt, 0.05) << i;
    EXPECT_LT(dt, 0.2) << i;
  }
  EXPECT_GT(r.scans.front().t, r.imu.front().t);
  EXPECT_LT(r.scans.back().t, r.imu.back().t + 0.1);
}

TEST(RadarRealBag, ZeroVelocityAgreesWithTheImuAndMotionIsForward) {
  SKIP_WITHOUT_BAG();
  const RealRun& r = real_run();
  ASSERT_FALSE(r.scans.empty());
  const double t0 = r.imu.front().t;
  std::size_t agree = 0, imu_rest = 0, zero = 0, zero_at_imu_rest = 0, moving = 0, ok = 0;
  double max_lever_arm_speed = 0.0;  // |ω × p_I_R| at the zero-velocity scans
  std::size_t rest_window = 0, rest_window_zero = 0;
  double sum_vx = 0.0, max_speed = 0.0;
  for (const auto& s : r.scans) {
    const bool rest = imu_at_rest(r.imu, s.t);
    const bool z = s.ego.zero_velocity();
    if (z) {
      // Zero Doppler while the IMU turns (picked up, put down): rotation about a point near the
      // radar moves it by ω × p_I_R only, below the zero-velocity threshold.
      for (const auto& m : r.imu) {
        if (std::abs(m.t - s.t) <= 0.05) {
          max_lever_arm_speed = std::max(max_lever_arm_speed, m.gyro.cross(kP_I_R).norm());
        }
      }
    }
    imu_rest += rest;
    zero += z;
    zero_at_imu_rest += rest && z;
    agree += rest == z;
    const double rel = s.t - t0;
    if (rel < 13.0 || rel > 34.0) {  // README: at rest before ~13.6 s and after ~33.4 s
      ++rest_window;
      rest_window_zero += z;
    }
    if (rel > 14.0 && rel < 33.0) {
      ++moving;
      if (s.ego.status == EgoVelocityStatus::kOk) {
        ++ok;
        sum_vx += s.ego.v_R.x();
        max_speed = std::max(max_speed, s.ego.v_R.norm());
      }
    }
  }
  const double agreement = static_cast<double>(agree) / static_cast<double>(r.scans.size());
  const double mean_vx = ok > 0 ? sum_vx / static_cast<double>(ok) : 0.0;
  std::cout << "[ figures  ] scans " << r.scans.size() << ", IMU at rest " << imu_rest
            << ", zero velocity " << zero << " (" << zero_at_imu_rest << " both), agreement "
            << agreement << ", max |w x p_I_R| at zero velocity " << max_lever_arm_speed
            << " m/s; rest windows " << rest_window_zero << "/" << rest_window << " zero; moving "
            << ok << "/" << moving << " ok, mean v_x " << mean_vx << " m/s, max |v| " << max_speed
            << " m/s; " << 1e3 * r.seconds / static_cast<double>(r.scans.size())
            << " ms per scan\n";
  // Every scan the IMU calls at rest is zero velocity (the issue's ≥ 95 % criterion).
  EXPECT_GE(static_cast<double>(zero_at_imu_rest) / static_cast<double>(imu_rest), 0.95);
  EXPECT_GE(imu_rest, 100u);
  // The platform is handled without translating (rotation only) for ~90 more scans: the IMU's
  // "not at rest" is then no contradiction; the lever-arm speed stays below the 0.05 m/s threshold.
  EXPECT_LT(max_lever_arm_speed, 0.05);
  EXPECT_GE(agreement, 0.7);
  EXPECT_GE(static_cast<double>(rest_window_zero) / static_cast<double>(rest_window), 0.95);
  EXPECT_GE(static_cast<double>(ok) / static_cast<double>(moving), 0.8);
  EXPECT_GT(mean_vx, 0.3);
  EXPECT_LT(mean_vx, 0.8);
  EXPECT_LT(max_speed, 3.0);
}

/// RMS error [m/s] of predicting the radar-derived IMU velocity of scan k + h from scan k with
/// the integrated IMU (v_0(k) + ∫(R_0_I f + g_0) dt in the start frame 0), and with constant
/// velocity, over the moving scans. Attitude R_0_I from the gyro; gyro bias and gravity from the
/// first 10 s (at rest).
struct PairErrors {
  int pairs = 0;
  double rms_imu = 0.0;
  double rms_cv = 0.0;
};
PairErrors imu_prediction_errors(const RealRun& r, const Eigen::Matrix3d& R_I_R, std::size_t h) {
  const std::vector<ImuSample>& imu = r.imu;
  const double t0 = imu.front().t;
  Eigen::Vector3d bg = Eigen::Vector3d::Zero(), f0 = Eigen::Vector3d::Zero();
  int n0 = 0;
  for (const auto& s : imu) {
    if (s.t - t0 > 10.0) break;
    bg += s.gyro;
    f0 += s.acc;
    ++n0;
  }
  bg /= n0;
  const Eigen::Vector3d g0 = -f0 / n0;  // gravity in the start frame
  std::vector<Eigen::Matrix3d> R(imu.size(), Eigen::Matrix3d::Identity());  // R_0_I
  for (std::size_t i = 1; i < imu.size(); ++i) {
    const Eigen::Vector3d phi =
        (0.5 * (imu[i].gyro + imu[i - 1].gyro) - bg) * (imu[i].t - imu[i - 1].t);
    R[i] = phi.norm() < 1e-15
               ? R[i - 1]
               : Eigen::Matrix3d(R[i - 1] * Eigen::AngleAxisd(phi.norm(), phi.normalized()));
  }
  auto index_at = [&](double t) {
    const auto it = std::lower_bound(imu.begin(), imu.end(), t,
                                     [](const ImuSample& s, double tt) { return s.t < tt; });
    return std::min(static_cast<std::size_t>(it - imu.begin()), imu.size() - 1);
  };
  auto v0_of = [&](const ScanResult& s) {
    const std::size_t i = index_at(s.t);
    const Eigen::Vector3d v_I = R_I_R * s.ego.v_R - (imu[i].gyro - bg).cross(kP_I_R);
    return Eigen::Vector3d(R[i] * v_I);
  };
  PairErrors out;
  double sse_imu = 0.0, sse_cv = 0.0;
  for (std::size_t k = 0; k + h < r.scans.size(); ++k) {
    const ScanResult& a = r.scans[k];
    const ScanResult& b = r.scans[k + h];
    if (a.ego.status != EgoVelocityStatus::kOk || b.ego.status != EgoVelocityStatus::kOk) continue;
    if (b.t - a.t > 0.12 * static_cast<double>(h)) continue;  // a scan missing in between
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    for (std::size_t i = index_at(a.t) > 0 ? index_at(a.t) - 1 : 0;
         i < imu.size() && imu[i].t < b.t; ++i) {
      const double t_next = std::min(b.t, i + 1 < imu.size() ? imu[i + 1].t : b.t);
      const double t_this = std::max(a.t, imu[i].t);
      if (t_next > t_this) dv += (R[i] * imu[i].acc + g0) * (t_next - t_this);
    }
    const Eigen::Vector3d va = v0_of(a), vb = v0_of(b);
    sse_imu += (va + dv - vb).squaredNorm();
    sse_cv += (va - vb).squaredNorm();
    ++out.pairs;
  }
  out.rms_imu = std::sqrt(sse_imu / std::max(1, out.pairs));
  out.rms_cv = std::sqrt(sse_cv / std::max(1, out.pairs));
  return out;
}

TEST(RadarRealBag, ConsecutiveVelocitiesAgreeWithTheIntegratedImu) {
  // IMU plausibility of the radar's velocities and of the extrinsic rotation: the handheld
  // platform accelerates by several m/s², so over 0.5–1 s the IMU must predict the change of the
  // radar's velocity far better than the constant-velocity guess. It does with the published
  // rotation applied to the sensor's own frame (R_I_R_cloud); applied to the driver's x-forward
  // cloud as it stands, the published rotation is worse than no IMU at all.
  SKIP_WITHOUT_BAG();
  const RealRun& r = real_run();
  for (std::size_t h : {5u, 10u}) {
    const PairErrors cloud = imu_prediction_errors(r, R_I_R_cloud(), h);
    const PairErrors as_published = imu_prediction_errors(r, R_I_R_published(), h);
    std::cout << "[ figures  ] " << cloud.pairs << " moving scan pairs " << h
              << " scans apart: IMU prediction off by " << cloud.rms_imu
              << " m/s RMS (published rotation as is: " << as_published.rms_imu
              << "), constant velocity " << cloud.rms_cv << " m/s\n";
    ASSERT_GT(cloud.pairs, 150);
    EXPECT_LT(cloud.rms_imu, 0.3);
    EXPECT_LT(cloud.rms_imu, 0.35 * cloud.rms_cv);
    EXPECT_GT(as_published.rms_imu, as_published.rms_cv);
  }
}

}  // namespace
}  // namespace fire_livwo
