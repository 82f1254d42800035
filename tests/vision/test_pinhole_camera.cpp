// Pinhole camera with plumb-bob distortion: the projection against cv::projectPoints, the
// analytic ∂uv/∂p_C against central differences and Ceres Jets, the per-level in-image test
// (no sample of an accepted patch leaves the level, 4 levels included), and the OpenCV
// calibration reader (both matrix spellings, errors naming the file and the key).
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/opencv_calibration.hpp>
#include <fire_livwo/vision/patch.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

#include "vision/textured_plane.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

namespace fl = fire_livwo;

namespace {

std::vector<fl::Vec3d> points_in_view(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), z(0.5, 8.0);
  std::vector<fl::Vec3d> pts;
  for (int i = 0; i < n; ++i) {
    const double d = z(rng);
    pts.emplace_back(xy(rng) * d, xy(rng) * d * 0.8, d);
  }
  return pts;
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "fire_livwo_vision_" + name;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

// The message of the exception `fn` throws (empty when it throws none of type E).
template <class E, class Fn>
std::string message_of(Fn fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(PinholeCamera, ProjectionMatchesOpenCvProjectPoints) {
  const fl::CameraIntrinsics K = fl::test::test_intrinsics();
  const fl::PinholeCamera cam(K);
  const auto pts = points_in_view(3, 200);
  std::vector<cv::Point3d> obj;
  for (const auto& p : pts) obj.emplace_back(p.x(), p.y(), p.z());
  const cv::Matx33d M(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  const std::vector<double> dist{K.k1, K.k2, K.p1, K.p2};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), M, dist, img);
  double worst = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const fl::Vec2d uv = cam.project(pts[i], nullptr);
    const fl::Vec2d uv_t = cam.project<double>(pts[i]);
    worst = std::max(worst, (uv - fl::Vec2d(img[i].x, img[i].y)).norm());
    EXPECT_LT((uv - uv_t).norm(), 1e-10);  // the templated and the Jacobian versions agree
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(PinholeCamera, JacobianMatchesNumericAndJets) {
  const fl::PinholeCamera cam(fl::test::test_intrinsics());
  using Jet = ceres::Jet<double, 3>;
  for (const fl::Vec3d& p : points_in_view(11, 50)) {
    fl::ProjectionJacobian J;
    cam.project(p, &J);
    fl::ProjectionJacobian Jn, Ja;
    constexpr double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      fl::Vec3d d = fl::Vec3d::Zero();
      d(j) = h;
      Jn.col(j) =
          (cam.project(fl::Vec3d(p + d), nullptr) - cam.project(fl::Vec3d(p - d), nullptr)) /
          (2.0 * h);
    }
    const fl::Vec3<Jet> pj(Jet(p.x(), 0), Jet(p.y(), 1), Jet(p.z(), 2));
    const fl::Vec2<Jet> uv = cam.project<Jet>(pj);
    for (int i = 0; i < 2; ++i) Ja.row(i) = uv(i).v.transpose();
    EXPECT_LT((J - Ja).norm() / Ja.norm(), 1e-12) << J << "\nvs Jet\n" << Ja;
    EXPECT_LT((J - Jn).norm() / Jn.norm(), 1e-7) << J << "\nvs numeric\n" << Jn;
  }
}

TEST(PinholeCamera, UnprojectInvertsProjectAndItsJacobian) {
  const fl::PinholeCamera cam(fl::test::test_intrinsics());
  for (const fl::Vec3d& p : points_in_view(5, 50)) {
    const fl::Vec2d uv = cam.project(p, nullptr);
    const fl::Vec3d ray = cam.ray(uv);
    EXPECT_LT((ray - p / p.z()).norm(), 1e-10);
    // ∂(x, y)/∂uv · ∂uv/∂(x, y) = I.
    fl::ProjectionJacobian J;
    cam.project(fl::Vec3d(ray), &J);
    const Eigen::Matrix2d back = cam.unproject_jacobian(uv) * J.leftCols<2>();
    EXPECT_LT((back - Eigen::Matrix2d::Identity()).norm(), 1e-8);
  }
}

TEST(PinholeCamera, InImageKeepsEveryPatchSampleInsideItsLevel) {
  // A 640×512 camera over 4 levels (80×64 on level 3), the case where FAST-LIVO2's single
  // level-0 border lets a coarse patch read outside the image: every pixel uv accepted at
  // level l with margin kPatchHalfExtent keeps all 64 samples in [0, w_l − 1] × [0, h_l − 1].
  fl::CameraIntrinsics K = fl::test::test_intrinsics();
  K.width = 641;  // odd sizes: pyrDown rounds up
  K.height = 511;
  const fl::PinholeCamera cam(K);
  for (int level = 0; level < 4; ++level) {
    const int w = cam.level_width(level), h = cam.level_height(level);
    int accepted = 0, rejected = 0;
    for (double u = -20.0; u < K.width + 20.0; u += 0.37) {
      for (double v : {-3.0, 0.0, 10.0, 27.9, 28.0, 28.1, 250.0, 480.0, 495.9, 496.1, 510.0}) {
        if (!cam.in_image(fl::Vec2d(u, v), fl::kPatchHalfExtent, level)) {
          ++rejected;
          continue;
        }
        ++accepted;
        const double s = std::ldexp(1.0, -level);
        for (int k = 0; k < fl::kPatchArea; ++k) {
          const fl::Vec2d q = fl::Vec2d(u, v) * s + fl::patch_offset(k);
          ASSERT_GE(q.x(), 0.0);
          ASSERT_GE(q.y(), 0.0);
          ASSERT_LE(q.x(), w - 1.0) << "level " << level << " u " << u;
          ASSERT_LE(q.y(), h - 1.0) << "level " << level << " v " << v;
        }
      }
    }
    EXPECT_GT(accepted, 0);
    EXPECT_GT(rejected, 0);
  }
  EXPECT_EQ(cam.level_width(3), 81);
  EXPECT_EQ(cam.level_height(3), 64);
  // The margin is in level pixels: 3.5 px at level 3 is 28 px at level 0.
  EXPECT_TRUE(cam.in_image(fl::Vec2d(320.0, 28.0), 3.5, 3));
  EXPECT_FALSE(cam.in_image(fl::Vec2d(320.0, 27.9), 3.5, 3));
  EXPECT_FALSE(cam.in_image(fl::Vec2d(std::nan(""), 100.0), 3.5, 0));
  EXPECT_FALSE(cam.in_image(fl::Vec2d(100.0, 100.0), 3.5, -1));
}

TEST(PinholeCamera, RejectsImpossibleIntrinsics) {
  fl::CameraIntrinsics K = fl::test::test_intrinsics();
  K.fx = 0.0;
  EXPECT_NE(message_of<std::invalid_argument>([&] { fl::PinholeCamera c(K); }).find("fx"),
            std::string::npos);
  K = fl::test::test_intrinsics();
  K.width = 0;
  EXPECT_NE(message_of<std::invalid_argument>([&] { fl::PinholeCamera c(K); }).find("size"),
            std::string::npos);
}

TEST(OpenCvCalibration, ReadsWhatCvFileStorageWrites) {
  const fl::CameraIntrinsics K = fl::test::test_intrinsics();
  const std::string path = temp_path("opencv.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << K.width << "image_height" << K.height;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1));
    fs << "distortion_coefficients" << cv::Mat(cv::Matx<double, 1, 5>(K.k1, K.k2, K.p1, K.p2, 0.0));
  }
  const fl::CameraIntrinsics L = fl::load_opencv_camera_intrinsics(path);
  EXPECT_EQ(L.width, K.width);
  EXPECT_EQ(L.height, K.height);
  EXPECT_EQ(L.fx, K.fx);
  EXPECT_EQ(L.fy, K.fy);
  EXPECT_EQ(L.cx, K.cx);
  EXPECT_EQ(L.cy, K.cy);
  EXPECT_EQ(L.k1, K.k1);
  EXPECT_EQ(L.k2, K.k2);
  EXPECT_EQ(L.p1, K.p1);
  EXPECT_EQ(L.p2, K.p2);
  std::remove(path.c_str());
}

TEST(OpenCvCalibration, ReadsRosCameraCalibrationStyle) {
  // ROS camera_calibration writes plain maps (rows, cols, data) and no %YAML header.
  const std::string path = temp_path("ros.yaml");
  write_text(path,
             "image_width: 640\n"
             "image_height: 512\n"
             "camera_name: mvs\n"
             "camera_matrix:\n  rows: 3\n  cols: 3\n"
             "  data: [612.5, 0, 320.25, 0, 611.75, 255.5, 0, 0, 1]\n"
             "distortion_model: plumb_bob\n"
             "distortion_coefficients:\n  rows: 1\n  cols: 4\n"
             "  data: [-0.1, 0.02, 0.001, -0.002]\n");
  const fl::CameraIntrinsics L = fl::load_opencv_camera_intrinsics(path);
  EXPECT_EQ(L.width, 640);
  EXPECT_EQ(L.height, 512);
  EXPECT_DOUBLE_EQ(L.fx, 612.5);
  EXPECT_DOUBLE_EQ(L.fy, 611.75);
  EXPECT_DOUBLE_EQ(L.cx, 320.25);
  EXPECT_DOUBLE_EQ(L.cy, 255.5);
  EXPECT_DOUBLE_EQ(L.k1, -0.1);
  EXPECT_DOUBLE_EQ(L.p2, -0.002);
  std::remove(path.c_str());
}

TEST(OpenCvCalibration, ErrorsNameTheFileAndTheKey) {
  const std::string missing = temp_path("does_not_exist.yaml");
  const std::string e0 =
      message_of<std::runtime_error>([&] { fl::load_opencv_camera_intrinsics(missing); });
  EXPECT_NE(e0.find(missing), std::string::npos) << e0;

  const std::string head = "%YAML:1.0\nimage_width: 640\nimage_height: 512\n";
  const std::string K =
      "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
      "  data: [600, 0, 320, 0, 600, 256, 0, 0, 1]\n";
  struct Case {
    std::string text, key;
  };
  const std::vector<Case> cases{
      {"%YAML:1.0\nimage_height: 512\n" + K, "image_width"},
      {head + "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 4\n  dt: d\n"
              "  data: [0, 0, 0, 0]\n",
       "camera_matrix"},
      {head + K, "distortion_coefficients"},
      {head + K +
           "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n"
           "  data: [0.1, 0, 0, 0, 0.05]\n",
       "distortion_coefficients"},  // k3 ≠ 0
      {head + K +
           "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 8\n  dt: d\n"
           "  data: [0, 0, 0, 0, 0, 0, 0, 0]\n",
       "distortion_coefficients"},  // rational model
      {"%YAML:1.0\nimage_width: 640\nimage_height: 512\n"
       "camera_matrix: !!opencv-matrix\n  rows: 2\n  cols: 2\n  dt: d\n  data: [1, 0, 0, 1]\n"
       "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 4\n  dt: d\n"
       "  data: [0, 0, 0, 0]\n",
       "camera_matrix"},
      {"%YAML:1.0\nimage_width: -640\nimage_height: 512\n" + K, "image_width"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = temp_path("bad" + std::to_string(i) + ".yaml");
    write_text(path, cases[i].text);
    const std::string e =
        message_of<std::invalid_argument>([&] { fl::load_opencv_camera_intrinsics(path); });
    EXPECT_NE(e.find(path), std::string::npos) << "case " << i << ": " << e;
    EXPECT_NE(e.find("'" + cases[i].key + "'"), std::string::npos) << "case " << i << ": " << e;
    std::remove(path.c_str());
  }
}
