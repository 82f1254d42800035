// The odometry's update stages (odometry.hpp): geometric → velocity → appearance, each on the
// previous posterior, and an appearance channel that keeps the covariance keeps it even when a
// velocity channel updated in the same frame (the case a shared second stage got wrong: there
// the wheel's information forced the camera's into P), and moves only what it measured. Mock
// channels measure one vector component each, so every number is known in closed form; no sensor
// model is involved.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>
#include <vector>

#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/fusion/odometry.hpp>

namespace fire_livwo {
namespace {

using Vec3 = Eigen::Vector3d;
using Cov = Eigen::Matrix<double, NavState::kDof, NavState::kDof>;

/// Measures the vector component `Comp` directly: r = (x.Comp − target) / σ on each axis.
template <ChannelKind K, UpdateStage S, class Comp>
class DirectChannel {
 public:
  static constexpr ChannelKind kKind = K;
  static constexpr UpdateStage kStage = S;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  DirectChannel(Vec3 target, double sigma, bool keep = false)
      : target_(std::move(target)), sigma_(sigma), keep_(keep) {}

  const char* name() const { return "direct"; }
  bool prepare(const ChannelContext<NavState>&, ChannelReport& report) {
    report.kind = K;
    report.has_data = true;
    report.observability = observability;
    contributed_ = false;
    return true;
  }
  void set_weight(double w) { weight_ = w; }
  double weight() const { return weight_; }
  void begin_update(const NavState& x, const Cov& P) {
    priors_x.push_back(x);
    priors_P.push_back(P);
  }
  void accumulate(const NavState& x, int, InformationAccumulator<NavState>& acc) {
    if (weight_ <= 0.0) return;
    const double info = weight_ / (sigma_ * sigma_);
    const Vec3 e = x.get<Comp>() - target_;
    acc.add_information<ComponentList<Comp>>(Eigen::Matrix3d::Identity() * info, e * info,
                                             e.squaredNorm() * info, 1, 3);
    contributed_ = true;
  }
  void finish(const NavState&, ChannelReport& report) { report.matched = contributed_ ? 3 : 0; }
  bool contributed() const { return contributed_; }
  bool inconsistent() const { return false; }
  bool keeps_covariance() const { return keep_; }
  const Matrix6& prior_information() const { return information_; }
  std::size_t insert(VoxelMap&, const NavState&, const Matrix6&) { return 0; }

  double observability = std::numeric_limits<double>::quiet_NaN();  ///< reported (O_V)
  std::vector<NavState> priors_x;  ///< the stage priors begin_update() saw
  std::vector<Cov> priors_P;

 private:
  Vec3 target_;
  double sigma_;
  bool keep_;
  double weight_ = 0.0;
  bool contributed_ = false;
  Matrix6 information_ = Matrix6::Identity() * 1.0e4;  // well constrained: never degenerate
};

using Geometric = DirectChannel<ChannelKind::kLidar, UpdateStage::kGeometric, nav::p_G_I>;
using Velocity = DirectChannel<ChannelKind::kWheel, UpdateStage::kVelocity, nav::v_G>;
using Appearance = DirectChannel<ChannelKind::kCamera, UpdateStage::kAppearance, nav::p_G_I>;

LioConfig all_on() {
  LioConfig c;
  c.policy.mode = FusionMode::kAll;  // every channel weight 1
  return c;
}

/// A static robot: 1 s of IMU at rest for the initialisation, then 0.1 s frames.
std::vector<LioFrame> static_frames(int n) {
  constexpr double kRate = 200.0;
  std::vector<LioFrame> frames;
  const auto sample = [](int k) {
    ImuSample s;
    s.t = k / kRate;
    s.acc = Vec3(0.0, 0.0, 9.81);
    return s;
  };
  int k = 0;
  double t_end = 1.0;
  for (int f = 0; f < n; ++f, t_end += 0.1) {
    LioFrame frame;
    frame.t_begin = t_end - 0.1;
    frame.scan.t = frame.t_begin;
    frame.t_end = t_end;
    for (; k / kRate < t_end + 1e-9; ++k) frame.imu.push_back(sample(k));
    frame.imu.push_back(sample(k));  // the first sample at or after t_end
    frame.imu_covers_end = true;
    frames.push_back(std::move(frame));
  }
  return frames;
}

const Vec3 kCameraTarget(0.01, -0.004, 0.002);  // where the appearance channel pulls [m]

template <class... Ch>
using NavOdometry = Odometry<NavState, Ch...>;

TEST(OdometryStages, AppearanceRunsLastAndKeepsTheCovarianceBesideAVelocityUpdate) {
  NavOdometry<Geometric, Velocity> lv(all_on(), Geometric(Vec3::Zero(), 0.05),
                                      Velocity(Vec3::Zero(), 0.05));
  NavOdometry<Geometric, Velocity, Appearance> keep(
      all_on(), Geometric(Vec3::Zero(), 0.05), Velocity(Vec3::Zero(), 0.05),
      Appearance(kCameraTarget, 0.005, /*keep=*/true));
  NavOdometry<Geometric, Velocity, Appearance> shrink(
      all_on(), Geometric(Vec3::Zero(), 0.05), Velocity(Vec3::Zero(), 0.05),
      Appearance(kCameraTarget, 0.005, /*keep=*/false));

  int updated = 0;
  for (const LioFrame& frame : static_frames(30)) {
    const auto a = lv.process(frame);
    const auto b = keep.process(frame);
    const auto c = shrink.process(frame);
    ASSERT_EQ(a.status, b.status);
    if (b.status != LioStatus::kOk) continue;
    ++updated;
    ASSERT_TRUE(b.velocity_update.updated);
    ASSERT_TRUE(b.appearance_update.updated);
    EXPECT_FALSE(a.appearance_update.updated);  // no appearance channel, no stage
    const auto& seen = keep.channel<Appearance>();
    ASSERT_EQ(seen.priors_P.size(), static_cast<std::size_t>(updated));
    if (updated == 1) {
      // The appearance stage's prior is the velocity posterior: what the geometric + velocity
      // odometry ended this frame with (both have seen identical inputs up to here).
      EXPECT_LT((seen.priors_P.back() - a.covariance).cwiseAbs().maxCoeff(),
                1e-12 * a.covariance.cwiseAbs().maxCoeff());
      EXPECT_LT((seen.priors_x.back().get<nav::v_G>() - a.state.get<nav::v_G>()).norm(), 1e-12);
      EXPECT_LT((seen.priors_x.back().get<nav::p_G_I>() - a.T_G_I.p).norm(), 1e-12);
    }
    // Kept: P is exactly the stage's prior, although the velocity stage updated this frame ...
    EXPECT_EQ((b.covariance - seen.priors_P.back()).cwiseAbs().maxCoeff(), 0.0)
        << "frame " << updated;
    // ... and it corrects only what its rows measured: the velocity (correlated with the position
    // in the prior) stays where the velocity stage left it.
    EXPECT_EQ((b.state.get<nav::v_G>() - seen.priors_x.back().get<nav::v_G>()).norm(), 0.0);
    EXPECT_EQ((b.state.get<nav::b_a>() - seen.priors_x.back().get<nav::b_a>()).norm(), 0.0);
    // ... while the position moved toward the appearance measurement.
    EXPECT_GT(b.T_G_I.p.x() - a.T_G_I.p.x(), 1e-3) << "frame " << updated;
    EXPECT_LT(b.T_G_I.p.y() - a.T_G_I.p.y(), -4e-4) << "frame " << updated;
    // Not kept: its information enters P (σ_cam 5 mm against a prior of centimetres).
    constexpr int p0 = NavState::offset<nav::p_G_I>();
    EXPECT_LT(c.covariance(p0, p0), 0.5 * b.covariance(p0, p0)) << "frame " << updated;
  }
  EXPECT_GE(updated, 25);
}

TEST(OdometryStages, AVelocityChannelWithoutTheHookShrinksTheCovariance) {
  // A velocity-stage channel that does not keep P (the wheel, the Doppler) updates it: its
  // stage is not an appearance stage in disguise.
  NavOdometry<Geometric> g(all_on(), Geometric(Vec3::Zero(), 0.05));
  NavOdometry<Geometric, Velocity> gv(all_on(), Geometric(Vec3::Zero(), 0.05),
                                      Velocity(Vec3::Zero(), 0.05));
  constexpr int v0 = NavState::offset<nav::v_G>();
  int compared = 0;
  for (const LioFrame& frame : static_frames(10)) {
    const auto a = g.process(frame);
    const auto b = gv.process(frame);
    if (a.status != LioStatus::kOk) continue;
    ++compared;
    EXPECT_LT(b.covariance(v0, v0), a.covariance(v0, v0));
  }
  EXPECT_GE(compared, 5);
}

// One map, one map error (odometry.hpp): a geometric channel that models the map's pose error
// (the LiDAR) receives the pose information of another matched against the same map (the radar
// points) and applies its model to the sum; without the model in force the other adds its own.
// The model here: a common position error of σ_m marginalised out (H ← (I + H P_m)⁻¹ H).
struct PositionRows {
  Vec3 target;
  double sigma;
};
PoseInformation position_rows(const NavState& x, const PositionRows& r) {
  PoseInformation b;
  const double info = 1.0 / (r.sigma * r.sigma);
  const Vec3 e = x.get<nav::p_G_I>() - r.target;
  b.H.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * info;
  b.g.tail<3>() = e * info;
  b.cost = e.squaredNorm() * info;
  b.rows = 3;
  return b;
}
using PoseComps = ComponentList<nav::R_G_I, nav::p_G_I>;

class MapModelChannel {
 public:
  static constexpr ChannelKind kKind = ChannelKind::kLidar;
  static constexpr UpdateStage kStage = UpdateStage::kGeometric;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  /// `built_in`: rows of another sensor this channel measures itself (the reference).
  MapModelChannel(PositionRows own, double map_sigma, bool models,
                  std::vector<PositionRows> built_in = {})
      : own_(own), map_sigma_(map_sigma), models_(models), built_in_(std::move(built_in)) {}
  const char* name() const { return "map model"; }
  bool prepare(const ChannelContext<NavState>&, ChannelReport& report) {
    report.kind = kKind;
    report.has_data = true;
    return true;
  }
  void set_weight(double w) { weight_ = w; }
  double weight() const { return weight_; }
  bool models_map_error() const { return models_ && weight_ > 0.0; }
  void accumulate(const NavState& x, int it, InformationAccumulator<NavState>& acc) {
    accumulate(x, it, acc, nullptr);
  }
  void accumulate(const NavState& x, int, InformationAccumulator<NavState>& acc,
                  const PoseInformation* shared) {
    if (!(weight_ > 0.0)) return;
    PoseInformation b = position_rows(x, own_);
    for (const PositionRows& r : built_in_) add(b, position_rows(x, r));
    if (shared != nullptr) add(b, *shared), ++received;
    if (models_) {
      Matrix6 P_m = Matrix6::Zero();
      P_m.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * map_sigma_ * map_sigma_;
      const Eigen::PartialPivLU<Matrix6> lu(Matrix6::Identity() + b.H * P_m);
      b.H = lu.solve(b.H);
      b.H = 0.5 * (b.H + b.H.transpose()).eval();
      b.g = lu.solve(b.g);
    }
    acc.add_information<PoseComps>(b.H, b.g, b.cost, b.rows, b.rows);
  }
  void finish(const NavState&, ChannelReport& report) { report.matched = 3; }
  bool contributed() const { return weight_ > 0.0; }
  bool inconsistent() const { return false; }
  const Matrix6& prior_information() const { return information_; }
  std::size_t insert(VoxelMap&, const NavState&, const Matrix6&) { return 0; }

  int received = 0;  ///< iterations that brought another channel's information

 private:
  static void add(PoseInformation& a, const PoseInformation& b) {
    a.H += b.H, a.g += b.g, a.cost += b.cost, a.rows += b.rows;
  }
  PositionRows own_;
  double map_sigma_;
  bool models_;
  std::vector<PositionRows> built_in_;
  double weight_ = 0.0;
  Matrix6 information_ = Matrix6::Identity() * 1.0e4;
};

class SharingChannel {
 public:
  static constexpr ChannelKind kKind = ChannelKind::kRadar;
  static constexpr UpdateStage kStage = UpdateStage::kGeometric;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  explicit SharingChannel(PositionRows rows) : rows_(rows) {}
  const char* name() const { return "sharing"; }
  bool prepare(const ChannelContext<NavState>&, ChannelReport& report) {
    report.kind = kKind;
    report.has_data = true;
    return true;
  }
  void set_weight(double w) { weight_ = w; }
  double weight() const { return weight_; }
  bool pose_information(const NavState& x, int, PoseInformation& sum) {
    if (!(weight_ > 0.0)) return false;
    const PoseInformation b = position_rows(x, rows_);
    sum.H += b.H, sum.g += b.g, sum.cost += b.cost, sum.rows += b.rows;
    ++handed;
    return true;
  }
  void accumulate(const NavState& x, int it, InformationAccumulator<NavState>& acc) {
    PoseInformation b;
    if (!pose_information(x, it, b)) return;
    --handed, ++direct;
    acc.add_information<PoseComps>(b.H, b.g, b.cost, b.rows, b.rows);
  }
  void finish(const NavState&, ChannelReport& report) { report.matched = 3; }
  bool contributed() const { return weight_ > 0.0; }
  bool inconsistent() const { return false; }
  const Matrix6& prior_information() const { return information_; }
  std::size_t insert(VoxelMap&, const NavState&, const Matrix6&) { return 0; }
  bool inserts_beside_map_model() const { return false; }

  int handed = 0;  ///< iterations whose rows went to the map-error channel
  int direct = 0;  ///< iterations whose rows it added itself

 private:
  PositionRows rows_;
  double weight_ = 0.0;
  Matrix6 information_ = Matrix6::Identity() * 1.0e4;
};

const PositionRows kLidarRows{Vec3::Zero(), 0.01};
const PositionRows kRadarRows{Vec3(0.02, -0.01, 0.0), 0.03};

TEST(OdometryStages, TheMapErrorIsModelledOnceForEveryChannelMatchedToTheMap) {
  // Joint: the radar's rows go into the LiDAR's model; the reference measures both itself.
  NavOdometry<MapModelChannel, SharingChannel> joint(
      all_on(), MapModelChannel(kLidarRows, 0.01, true), SharingChannel(kRadarRows));
  NavOdometry<MapModelChannel> reference(all_on(),
                                         MapModelChannel(kLidarRows, 0.01, true, {kRadarRows}));
  // Apart: the radar adds its own rows beside the modelled LiDAR block (what the odometry did
  // before): more information than the map allows.
  NavOdometry<MapModelChannel, Geometric> apart(all_on(), MapModelChannel(kLidarRows, 0.01, true),
                                                Geometric(kRadarRows.target, kRadarRows.sigma));
  constexpr int p0 = NavState::offset<nav::p_G_I>();
  int compared = 0;
  for (const LioFrame& frame : static_frames(20)) {
    const auto a = joint.process(frame);
    const auto b = reference.process(frame);
    const auto c = apart.process(frame);
    ASSERT_EQ(a.status, b.status);
    if (a.status != LioStatus::kOk) continue;
    ++compared;
    EXPECT_LT((a.covariance - b.covariance).cwiseAbs().maxCoeff(),
              1e-9 * b.covariance.cwiseAbs().maxCoeff());
    EXPECT_LT((a.T_G_I.p - b.T_G_I.p).norm(), 1e-9);
    EXPECT_LT(c.covariance(p0, p0), 0.9 * a.covariance(p0, p0)) << "frame " << compared;
  }
  EXPECT_GE(compared, 15);
  EXPECT_GT(joint.channel<MapModelChannel>().received, 0);
  EXPECT_GT(joint.channel<SharingChannel>().handed, 0);
  EXPECT_EQ(joint.channel<SharingChannel>().direct, 0);
}

TEST(OdometryStages, WithoutAMapErrorModelInForceTheOtherChannelAddsItsOwn) {
  NavOdometry<MapModelChannel, SharingChannel> odo(
      all_on(), MapModelChannel(kLidarRows, 0.01, false), SharingChannel(kRadarRows));
  NavOdometry<MapModelChannel> reference(all_on(),
                                         MapModelChannel(kLidarRows, 0.01, false, {kRadarRows}));
  int compared = 0;
  for (const LioFrame& frame : static_frames(10)) {
    const auto a = odo.process(frame);
    const auto b = reference.process(frame);
    if (a.status != LioStatus::kOk) continue;
    ++compared;
    EXPECT_LT((a.covariance - b.covariance).cwiseAbs().maxCoeff(),
              1e-9 * b.covariance.cwiseAbs().maxCoeff());
  }
  EXPECT_GE(compared, 5);
  EXPECT_EQ(odo.channel<MapModelChannel>().received, 0);
  EXPECT_EQ(odo.channel<SharingChannel>().handed, 0);
  EXPECT_GT(odo.channel<SharingChannel>().direct, 0);
}

// Mutable access to the camera stand-in between frames.
class CameraOdometry : public NavOdometry<Geometric, Appearance> {
 public:
  using NavOdometry<Geometric, Appearance>::NavOdometry;
  Appearance& camera() { return channel_mut<Appearance>(); }
};

TEST(OdometryStages, TheCameraObservabilityDrivesTheAdaptivePolicy) {
  // `full`: LIV while the image is clear; O_V below policy.o_v_threshold for enter_frames
  // frames → LIVR (camera down-weighted); clear again for leave_frames → LIV.
  LioConfig c;
  c.policy.mode = FusionMode::kAdaptive;
  c.policy.switch_on_visual = true;
  CameraOdometry odo(c, Geometric(Vec3::Zero(), 0.05), Appearance(kCameraTarget, 0.005, true));
  const std::vector<LioFrame> frames = static_frames(60);
  std::vector<FusionMode> modes;
  std::vector<double> camera_weights;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    // Frames 0-19 clear, 20-39 smoke, 40-59 clear.
    odo.camera().observability = (i >= 20 && i < 40) ? 0.1 : 0.8;
    const auto r = odo.process(frames[i]);
    modes.push_back(r.decision.mode);
    camera_weights.push_back(r.decision.weights[ChannelKind::kCamera]);
  }
  EXPECT_EQ(modes[19], FusionMode::kLiv);
  EXPECT_EQ(modes[20 + c.policy.enter_frames - 2], FusionMode::kLiv);  // not yet: hysteresis
  EXPECT_EQ(modes[20 + c.policy.enter_frames - 1], FusionMode::kLivr);
  EXPECT_EQ(camera_weights[30], c.policy.camera_weight_degraded);
  EXPECT_EQ(modes[39], FusionMode::kLivr);
  EXPECT_EQ(modes[40 + c.policy.leave_frames - 2], FusionMode::kLivr);
  EXPECT_EQ(modes[40 + c.policy.leave_frames - 1], FusionMode::kLiv);
  EXPECT_EQ(camera_weights[59], 1.0);
}

}  // namespace
}  // namespace fire_livwo
