// associate_point_to_plane(): against the map queries it is made of, with the gate covariance's
// pose Jacobian taken by central differences (independent of the analytic J = [−R[p]×, I]), the
// residual σ without the current pose term, the wide search under a large pose uncertainty, and
// no match where there is no plane.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

#include "map_test_utils.hpp"

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/map/point_plane_association.hpp>

namespace fire_livwo {
namespace {

using test::plane_patch;
using Mat6d = Eigen::Matrix<double, 6, 6>;

// A floor z = 0.25 m over x, y ∈ [0, 2] m (16 root voxels of 0.5 m).
VoxelMap floor_map() {
  VoxelMap map;
  std::mt19937 rng(21);
  map.insert(plane_patch(rng, Eigen::Vector3d(1.0, 1.0, 0.25), Eigen::Vector3d::UnitX(),
                         Eigen::Vector3d::UnitY(), 0.99, 0.99, 3000, 0.005));
  return map;
}

Mat6d random_spd6(std::mt19937& rng, double scale) {
  std::normal_distribution<double> g(0.0, 1.0);
  Mat6d A;
  for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = g(rng);
  return scale * (A * A.transpose() / 6.0 + 0.1 * Mat6d::Identity());
}

// J P Jᵀ with J = ∂(R·Exp(δθ)·p + t + δp)/∂(δθ, δp) by central differences.
Mat3d numeric_pose_term(const Mat3d& R, const Vec3d& p_I, const Mat6d& P) {
  Eigen::Matrix<double, 3, 6> J;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Vec3d d = Vec3d::Zero();
    d(k) = h;
    J.col(k) = (R * so3::Exp(d) * p_I - R * so3::Exp(Vec3d(-d)) * p_I) / (2.0 * h);
  }
  J.rightCols<3>().setIdentity();
  return J * P * J.transpose();
}

TEST(PointPlaneAssociation, EqualsTheMapQueryWithTheDocumentedGateAndSigma) {
  const VoxelMap map = floor_map();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 1.9), uz(-0.03, 0.03), ua(-0.5, 0.5);
  int found = 0;
  for (int k = 0; k < 500; ++k) {
    const Mat3d R = so3::Exp(Vec3d(ua(rng), ua(rng), 3.0 * ua(rng)));
    const Vec3d t(ua(rng), ua(rng), ua(rng));
    const Vec3d p_G(u(rng), u(rng), 0.25 + uz(rng));
    const Vec3d p_I = R.transpose() * (p_G - t);
    const Mat3d cov_I = random_spd6(rng, 1e-5).topLeftCorner<3, 3>();
    const Mat6d P = (k % 3 == 0) ? Mat6d::Zero() : random_spd6(rng, 1e-5);
    PointPlaneAssociationOptions opt;
    opt.variance_floor_m2 = (k % 2) * 1e-4;
    PointPlaneAssociation a;
    const bool ok = associate_point_to_plane(map, p_I, cov_I, R, t, P, opt, a);

    const Mat3d cov_meas = R * cov_I * R.transpose();
    const Mat3d cov_gate = cov_meas + numeric_pose_term(R, p_I, P);
    PlaneMatch ref;
    const bool ref_ok = map.find_plane(p_G, cov_gate, ref);
    ASSERT_EQ(ok, ref_ok) << k;
    if (!ok) continue;
    ++found;
    EXPECT_EQ(a.match.voxel, ref.voxel);
    EXPECT_EQ(a.match.layer, ref.layer);
    EXPECT_NEAR(a.match.sigma_sq_m2, ref.sigma_sq_m2, 1e-9 * ref.sigma_sq_m2);
    EXPECT_NEAR(a.normal_G.norm(), 1.0, 1e-12);
    EXPECT_TRUE(a.normal_G.isApprox(ref.normal, 1e-12));
    EXPECT_TRUE(a.center_G.isApprox(ref.center, 1e-12));
    EXPECT_NEAR(a.distance_m, ref.normal.dot(p_G - ref.center), 1e-12);
    // σ² = J_nq Σ_nq J_nqᵀ + nᵀ (R Σ_I Rᵀ + Σ_pose,Π) n + floor, written out here.
    Eigen::Matrix<double, 6, 1> J;
    J << p_G - ref.center, -ref.normal;
    const double s2 = J.dot(ref.plane_covariance * J) + ref.normal.dot(cov_meas * ref.normal) +
                      ref.plane_pose_variance_m2 + opt.variance_floor_m2;
    EXPECT_NEAR(a.sigma_m * a.sigma_m, s2, 1e-12 * s2);
    EXPECT_LT(a.sigma_m * a.sigma_m, ref.sigma_sq_m2 + opt.variance_floor_m2 + 1e-15);
  }
  EXPECT_GT(found, 250);  // the others fail the gate in both (checked above)
}

TEST(PointPlaneAssociation, PoseTermWidensTheGateButNotTheWeight) {
  const VoxelMap map = floor_map();
  const Mat3d R = Mat3d::Identity();
  const Vec3d t = Vec3d::Zero();
  const Mat3d cov_I = Mat3d::Identity() * 1e-6;  // 1 mm
  const Vec3d p_I(1.1, 0.9, 0.25 + 0.05);        // 5 cm above the floor: ≫ 3σ of the noise
  const PointPlaneAssociationOptions opt;
  PointPlaneAssociation a;
  EXPECT_FALSE(associate_point_to_plane(map, p_I, cov_I, R, t, Mat6d::Zero(), opt, a));
  Mat6d P = Mat6d::Zero();
  P.diagonal() << 1e-6, 1e-6, 1e-6, 4e-4, 4e-4, 4e-4;  // 2 cm position σ
  ASSERT_TRUE(associate_point_to_plane(map, p_I, cov_I, R, t, P, opt, a));
  EXPECT_NEAR(a.distance_m, 0.05, 0.01);
  // The weight is the one without the pose term: same σ as for a point on the plane without P.
  PointPlaneAssociation b;
  const Vec3d on(1.1, 0.9, a.center_G.z());
  ASSERT_TRUE(associate_point_to_plane(map, on, cov_I, R, t, Mat6d::Zero(), opt, b));
  EXPECT_LT(a.sigma_m, 0.01);
  EXPECT_NEAR(a.sigma_m, b.sigma_m, 0.1 * b.sigma_m);
}

TEST(PointPlaneAssociation, WideSearchReachesPlanesSeveralVoxelsAway) {
  const VoxelMap map = floor_map();
  const Vec3d p_I(1.1, 1.1, 1.3);  // 1.05 m above the floor, home voxel and neighbours empty
  const Mat3d cov_I = Mat3d::Identity() * 1e-6;
  Mat6d P = Mat6d::Zero();
  P.diagonal() << 1e-8, 1e-8, 1e-8, 0.16, 0.16, 0.16;  // 0.4 m position σ
  PointPlaneAssociationOptions opt;
  PointPlaneAssociation a;
  EXPECT_FALSE(associate_point_to_plane(map, p_I, cov_I, Mat3d::Identity(), Vec3d::Zero(), P, opt,
                                        a));  // find_plane: home voxel + fallback only
  opt.max_search_m = 1.0;
  ASSERT_TRUE(
      associate_point_to_plane(map, p_I, cov_I, Mat3d::Identity(), Vec3d::Zero(), P, opt, a));
  EXPECT_TRUE(a.match.from_neighbor);
  EXPECT_EQ(a.match.voxel.z, 0);
  EXPECT_NEAR(a.distance_m, 1.05, 0.02);
  // The search radius is min(3σ, max_search_m): 0.5 m does not reach the floor.
  opt.max_search_m = 0.5;
  EXPECT_FALSE(
      associate_point_to_plane(map, p_I, cov_I, Mat3d::Identity(), Vec3d::Zero(), P, opt, a));
  // With a zero pose covariance max_search_m is ignored (plain find_plane).
  opt.max_search_m = 1.0;
  const Vec3d near_floor(1.1, 1.1, 0.255);
  const Mat3d cov_1cm = Mat3d::Identity() * 1e-4;
  PlaneMatch ref;
  ASSERT_TRUE(map.find_plane(near_floor, cov_1cm, ref));
  ASSERT_TRUE(associate_point_to_plane(map, near_floor, cov_1cm, Mat3d::Identity(), Vec3d::Zero(),
                                       Mat6d::Zero(), opt, a));
  EXPECT_EQ(a.match.voxel, ref.voxel);
}

TEST(PointPlaneAssociation, NoPlaneNoMatch) {
  const VoxelMap empty;
  PointPlaneAssociation a;
  EXPECT_FALSE(associate_point_to_plane(empty, Vec3d(1, 2, 3), Mat3d::Identity() * 1e-4,
                                        Mat3d::Identity(), Vec3d::Zero(), Mat6d::Zero(),
                                        PointPlaneAssociationOptions{}, a));
  const VoxelMap map = floor_map();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(associate_point_to_plane(map, Vec3d(1.0, nan, 0.25), Mat3d::Identity() * 1e-4,
                                        Mat3d::Identity(), Vec3d::Zero(), Mat6d::Zero(),
                                        PointPlaneAssociationOptions{}, a));
}

}  // namespace
}  // namespace fire_livwo
