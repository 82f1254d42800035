// The radar model's properties (issue 8 item 5): persistent scatterers, specular smooth walls,
// mirror-image ghosts at a tunnel-like rate, quantisation, Doppler scale error, elevation FOV,
// wall range from the radar equation, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <fire_livwo/sim/radar_model.hpp>
#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo {
namespace {

/// A radar at the origin of G looking along +x (T_I_R = identity, body at rest).
TrajectoryState radar_at_origin(const Scenario& sc) {
  TrajectoryState x;
  x.R_G_I = sc.calibration.T_I_R.linear().transpose();
  x.p_G_I = -(x.R_G_I * sc.calibration.T_I_R.translation());
  return x;
}

/// A flat rectangle in the plane through `centre` spanned by unit axes e1, e2 (half sizes h1, h2),
/// subdivided in cells of about `cell` metres.
void add_plane(TriangleMesh& m, const Eigen::Vector3d& centre, const Eigen::Vector3d& e1,
               const Eigen::Vector3d& e2, double h1, double h2, WallTexture tex) {
  const int n1 = 40, n2 = 10;
  std::vector<std::uint32_t> v;
  for (int i = 0; i <= n1; ++i) {
    for (int j = 0; j <= n2; ++j) {
      v.push_back(m.add_vertex(
          centre + (-h1 + 2.0 * h1 * i / n1) * e1 + (-h2 + 2.0 * h2 * j / n2) * e2, 0.0));
    }
  }
  for (int i = 0; i < n1; ++i) {
    for (int j = 0; j < n2; ++j) {
      const auto a = v[static_cast<std::size_t>(i * (n2 + 1) + j)];
      const auto b = v[static_cast<std::size_t>((i + 1) * (n2 + 1) + j)];
      const auto c = v[static_cast<std::size_t>((i + 1) * (n2 + 1) + j + 1)];
      const auto d = v[static_cast<std::size_t>(i * (n2 + 1) + j + 1)];
      m.add_triangle(a, b, c, Material::kWall, tex);
      m.add_triangle(a, c, d, Material::kWall, tex);
    }
  }
}

/// Detections (label 0) in G of one scan.
std::vector<Eigen::Vector3d> detections_G(const RadarScan& scan, const TrajectoryState& x,
                                          const Eigen::Isometry3d& T_I_R, int label = 0) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Matrix3d R_G_R = x.R_G_I * T_I_R.linear();
  const Eigen::Vector3d o = x.p_G_I + x.R_G_I * T_I_R.translation();
  for (const RadarPoint& p : scan.points) {
    if (p.label == label) out.push_back(o + R_G_R * p.p_R.cast<double>());
  }
  return out;
}

TEST(RadarModel, StrongScatterersPersistAcrossFrames) {
  Scenario sc = resolve_scenario("mine");
  sc.noiseless = true;  // exact positions: a detection is its scatterer
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  // Consecutive frames (12.5 Hz) in Tunnel1 and Tunnel3: the share of a frame's detections that
  // the next frame detects again at the same point.
  for (double t0 : {60.0, 700.0}) {
    int kept = 0, total = 0;
    std::vector<Eigen::Vector3d> prev;
    for (int k = 0; k < 10; ++k) {
      const TrajectoryState x = traj.at(t0 + k / sc.radar.rate_hz);
      const std::vector<Eigen::Vector3d> cur = detections_G(radar.scan(x), x, sc.calibration.T_I_R);
      if (k > 0) {
        for (const auto& p : prev) {
          ++total;
          for (const auto& q : cur) {
            if ((p - q).norm() < 1e-3) {
              ++kept;
              break;
            }
          }
        }
      }
      prev = cur;
    }
    ASSERT_GT(total, 200) << "t0 " << t0;
    const double frac = static_cast<double>(kept) / total;
    std::printf("t0 = %.0f s: %.1f %% of %d detections seen again in the next frame\n", t0,
                100.0 * frac, total);
    EXPECT_GT(frac, 0.75) << "t0 " << t0;
  }
}

TEST(RadarModel, DetectionsFavourStrongScatterers) {
  Scenario sc = resolve_scenario("mine");
  sc.noiseless = true;
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  // RCS-weighted: the rock scatterers detected within 30 m have a larger mean RCS than all rock
  // scatterers there (near the radar every visible one clears the threshold; the strong ones
  // win because weaker returns of a range–Doppler cell are masked by its strongest).
  const TrajectoryState x = traj.at(60.0);
  const std::vector<Eigen::Vector3d> det = detections_G(radar.scan(x), x, sc.calibration.T_I_R);
  double sum_det = 0.0, sum_all = 0.0;
  int n_det = 0, n_all = 0;
  const Eigen::Vector3d o = x.p_G_I + x.R_G_I * sc.calibration.T_I_R.translation();
  for (const RadarScatterer& s : radar.scatterers()) {
    if (s.material != Material::kWall || (s.p_G - o).norm() > 30.0) continue;
    bool found = false;
    for (const auto& p : det) found = found || (p - s.p_G).norm() < 1e-3;
    sum_all += s.rcs_m2, ++n_all;
    if (found) sum_det += s.rcs_m2, ++n_det;
  }
  std::printf("kWall within 30 m: %d (mean RCS %.4f m²), detected %d (mean %.4f m²)\n", n_all,
              sum_all / n_all, n_det, sum_det / n_det);
  ASSERT_GT(n_det, 20);
  EXPECT_GT(sum_det / n_det, 1.5 * sum_all / n_all);  // measured 1.7×
}

TEST(RadarModel, SmoothWallsAreSpecularAtGrazingIncidence) {
  // A side wall 2 m to the left of a radar looking along it: incidence θ = atan(x/2) grows with
  // the distance x ahead. A rough (coal) wall returns at grazing incidence, a smooth
  // (shotcrete) one only near the normal.
  Scenario sc = resolve_scenario("corridor");
  sc.noiseless = true;
  for (WallTexture tex : {WallTexture::kRich, WallTexture::kRepetitive}) {
    TriangleMesh m;
    add_plane(m, Eigen::Vector3d(40.0, 2.0, 0.0), Eigen::Vector3d::UnitX(),
              Eigen::Vector3d::UnitZ(), 45.0, 3.0, tex);
    const World world(std::move(m));
    RadarSimulator radar(sc, world);
    int grazing = 0, near_normal = 0;
    for (int k = 0; k < 10; ++k) {
      TrajectoryState x = radar_at_origin(sc);
      x.s = 0.0;
      x.p_G_I.x() += 0.05 * k;
      for (const auto& p : detections_G(radar.scan(x), x, sc.calibration.T_I_R)) {
        const double theta = std::atan2(p.x() - x.p_G_I.x(), 2.0);
        (theta > 70.0 * M_PI / 180.0 ? grazing : near_normal) += 1;
      }
    }
    std::printf("%s wall: %d detections at incidence > 70°, %d below\n",
                tex == WallTexture::kRich ? "rough" : "smooth", grazing, near_normal);
    EXPECT_GT(near_normal, 10);
    if (tex == WallTexture::kRich) {
      EXPECT_GT(grazing, 50);
    } else {
      EXPECT_EQ(grazing, 0);
    }
  }
}

TEST(RadarModel, LargeFlatWallSeenBeyond100m) {
  Scenario sc = resolve_scenario("corridor");
  sc.noiseless = true;
  TriangleMesh m;
  add_plane(m, Eigen::Vector3d(105.0, 0.0, 0.0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
            10.0, 2.5, WallTexture::kWeak);
  const World world(std::move(m));
  RadarSimulator radar(sc, world);
  int n = 0;
  for (int k = 0; k < 5; ++k) {
    TrajectoryState x = radar_at_origin(sc);
    x.p_G_I.y() += 0.1 * k;
    for (const auto& p : detections_G(radar.scan(x), x, sc.calibration.T_I_R)) {
      EXPECT_NEAR(p.x(), 105.0, 0.01);
      ++n;
    }
  }
  std::printf("flat wall at 105 m: %d detections in 5 scans\n", n);
  EXPECT_GE(n, 5);
}

TEST(RadarModel, GhostFractionInTunnelsWithinBand) {
  const Scenario sc = resolve_scenario("mine");
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  const CentreLine line(sc);
  for (auto [s_from, name] : {std::pair{30.0, "Tunnel1"}, std::pair{180.0, "Tunnel3"}}) {
    // The time at which the robot passes s_from (the cruise is 0.3 m/s).
    double t = 0.0;
    while (traj.at(t).s < s_from) t += 0.5;
    RadarScanStats sum;
    int points = 0, outside = 0;
    for (int k = 0; k < 25; ++k) {
      const TrajectoryState x = traj.at(t + 0.4 * k);
      RadarScanStats st;
      const RadarScan scan = radar.scan(x, &st);
      points += static_cast<int>(scan.points.size());
      sum.ghosts += st.ghosts;
      sum.mirror_ghosts += st.mirror_ghosts;
      sum.detections += st.detections;
      // Ghosts lie behind the walls or under the floor.
      for (const auto& p : detections_G(scan, x, sc.calibration.T_I_R, 2)) {
        const double s = line.project(p, x.s);
        const CentreLinePoint c = line.at(s);
        const double lateral = std::abs((p - c.c).dot(c.left()));
        outside += lateral > 0.5 * sc.width_m - 0.3 || p.z() < c.c.z() + 0.1;
      }
    }
    const double frac = static_cast<double>(sum.ghosts) / points;
    std::printf(
        "%s: %d points/scan, ghosts %.1f %% (mirror images %.1f %%), %.1f %% of ghosts "
        "outside the tunnel\n",
        name, points / 25, 100.0 * frac, 100.0 * sum.mirror_ghosts / points,
        100.0 * outside / std::max(1, sum.ghosts));
    EXPECT_GE(frac, 0.10) << name;
    EXPECT_LE(frac, 0.30) << name;
    EXPECT_GT(static_cast<double>(outside) / sum.ghosts, 0.75) << name;
  }
}

TEST(RadarModel, MirrorGhostsHaveTheDopplerOfAStaticPoint) {
  // Without noise and quantisation: a surface point and a mirror ghost both obey d = −u·v_R at
  // their apparent position; a single-bounce ghost does not (the mean of its legs' rates).
  Scenario sc = resolve_scenario("mine");
  sc.calibration.noise.radar_doppler_mps = 0.0;
  sc.calibration.noise.radar_range_m = 0.0;
  sc.calibration.noise.radar_azimuth_rad = 0.0;
  sc.calibration.noise.radar_elevation_rad = 0.0;
  sc.radar.range_step_m = sc.radar.doppler_step_mps = sc.radar.angle_step_rad = 0.0;
  sc.radar.doppler_scale_error = 0.0;
  sc.radar.false_alarms_per_scan = 0;
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  int surface = 0, consistent_ghosts = 0, other_ghosts = 0;
  for (double t : {100.0, 400.0, 700.0}) {
    const TrajectoryState x = traj.at(t);
    const Eigen::Vector3d v_R = radar_velocity(x, sc.calibration.T_I_R);
    for (const RadarPoint& p : radar.scan(x).points) {
      const double static_d = -p.p_R.cast<double>().normalized().dot(v_R);
      const bool ok = std::abs(p.doppler - static_d) < 1e-4;
      if (p.label == 0) {
        EXPECT_TRUE(ok);
        ++surface;
      } else {
        (ok ? consistent_ghosts : other_ghosts) += 1;
      }
    }
  }
  EXPECT_GT(surface, 100);
  EXPECT_GT(consistent_ghosts, 10);
  EXPECT_GT(other_ghosts, 10);
}

TEST(RadarModel, OutputIsQuantisedToBins) {
  const Scenario sc = resolve_scenario("mine");
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  const RadarScan scan = radar.scan(traj.at(60.0));
  ASSERT_GT(scan.points.size(), 50u);
  std::map<long, int> doppler_bins;
  for (const RadarPoint& p : scan.points) {
    const Eigen::Vector3d q = p.p_R.cast<double>();
    const double r = q.norm();
    const double az = std::atan2(q.y(), q.x()), el = std::asin(q.z() / r);
    auto off_grid = [](double v, double step) { return std::abs(v / step - std::round(v / step)); };
    EXPECT_LT(off_grid(r, sc.radar.range_step_m), 1e-3) << r;
    EXPECT_LT(off_grid(az, sc.radar.angle_step_rad), 1e-3) << az;
    EXPECT_LT(off_grid(el, sc.radar.angle_step_rad), 1e-3) << el;
    EXPECT_LT(off_grid(p.doppler, sc.radar.doppler_step_mps), 1e-3) << p.doppler;
    ++doppler_bins[std::lround(p.doppler / sc.radar.doppler_step_mps)];
  }
  EXPECT_GT(doppler_bins.size(), 3u);
}

TEST(RadarModel, DopplerScaleError) {
  Scenario sc = resolve_scenario("mine");
  sc.calibration.noise.radar_doppler_mps = 0.0;
  sc.calibration.noise.radar_range_m = 0.0;
  sc.calibration.noise.radar_azimuth_rad = 0.0;
  sc.calibration.noise.radar_elevation_rad = 0.0;
  sc.radar.range_step_m = sc.radar.doppler_step_mps = sc.radar.angle_step_rad = 0.0;
  sc.radar.doppler_scale_error = 0.02;
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  const TrajectoryState x = traj.at(100.0);
  const Eigen::Vector3d v_R = radar_velocity(x, sc.calibration.T_I_R);
  int n = 0;
  for (const RadarPoint& p : radar.scan(x).points) {
    if (p.label != 0) continue;
    const double d = -p.p_R.cast<double>().normalized().dot(v_R);
    if (std::abs(d) < 0.05) continue;
    EXPECT_NEAR(p.doppler / d, 1.02, 1e-4);
    ++n;
  }
  EXPECT_GT(n, 50);
}

TEST(RadarModel, ElevationFieldOfView40Degrees) {
  const Scenario sc = resolve_scenario("mine");
  EXPECT_NEAR(sc.radar.fov_elevation_rad * 180.0 / M_PI, 40.0, 1e-9);
  Scenario clean = sc;
  clean.noiseless = true;
  const Trajectory traj(clean);
  const World world(clean);
  RadarSimulator radar(clean, world);
  double max_el = 0.0;
  for (double t : {60.0, 300.0, 700.0}) {
    for (const RadarPoint& p : radar.scan(traj.at(t)).points) {
      const Eigen::Vector3d q = p.p_R.cast<double>();
      max_el = std::max(max_el, std::abs(std::asin(q.z() / q.norm())) * 180.0 / M_PI);
    }
  }
  EXPECT_LE(max_el, 20.0 + 1e-6);
  EXPECT_GT(max_el, 16.0);  // more than the previous 30° fan
}

TEST(RadarModel, DeterministicForASeed) {
  const Scenario sc = resolve_scenario("mine");
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator a(sc, world), b(sc, world);
  for (double t : {60.0, 61.0}) {
    const RadarScan sa = a.scan(traj.at(t)), sb = b.scan(traj.at(t));
    ASSERT_EQ(sa.points.size(), sb.points.size());
    for (std::size_t i = 0; i < sa.points.size(); ++i) {
      EXPECT_EQ(sa.points[i].p_R, sb.points[i].p_R);
      EXPECT_EQ(sa.points[i].doppler, sb.points[i].doppler);
      EXPECT_EQ(sa.points[i].label, sb.points[i].label);
    }
  }
}

}  // namespace
}  // namespace fire_livwo
