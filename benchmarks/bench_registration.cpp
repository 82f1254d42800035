// Registration of the real scan pair (../shared/data/real/lidar_scan_pair: source 251371071.pcd
// onto target 251370668.pcd, from identity) — time and error against the published relative.txt,
// for ours and for PCL in the same binary:
//  - VoxelMapRegistration with its defaults (source 0.2 m grid, target 0.1 m grid, 0.5 m VoxelMap),
//    timed from the raw clouds: downsampling, map build and alignment;
//  - PCL GeneralizedIterativeClosestPoint on 0.2 m VoxelGrid clouds (the publisher's test setup),
//    timed from the raw clouds: voxel grids, kd-trees and covariances, alignment;
//  - PCL NormalDistributionsTransform, 1 m resolution, on the same 0.2 m grids.
// Counters: error_m, error_deg (against relative.txt), converged.
#include <benchmark/benchmark.h>

#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/ndt.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fire_livwo/map/pcd_io.hpp>
#include <fire_livwo/registration/voxel_map_registration.hpp>

namespace fl = fire_livwo;

namespace {

const std::string kDir = std::string(FIRE_LIVWO_SHARED_DIR) + "/data/real/lidar_scan_pair/";

struct Pair {
  std::vector<Eigen::Vector3d> source, target;
  pcl::PointCloud<pcl::PointXYZ>::Ptr source_pcl{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr target_pcl{new pcl::PointCloud<pcl::PointXYZ>};
  Eigen::Isometry3d relative = Eigen::Isometry3d::Identity();
};

const Pair& pair() {
  static const Pair p = [] {
    Pair q;
    for (const auto& e : fl::read_points_pcd(kDir + "251371071.pcd")) q.source.push_back(e.p_G);
    for (const auto& e : fl::read_points_pcd(kDir + "251370668.pcd")) q.target.push_back(e.p_G);
    if (pcl::io::loadPCDFile(kDir + "251371071.pcd", *q.source_pcl) != 0 ||
        pcl::io::loadPCDFile(kDir + "251370668.pcd", *q.target_pcl) != 0) {
      throw std::runtime_error("cannot read the PCD files in " + kDir);
    }
    std::ifstream f(kDir + "relative.txt");
    Eigen::Matrix4d M;
    for (int i = 0; i < 16; ++i) f >> M(i / 4, i % 4);
    if (!f) throw std::runtime_error("cannot read " + kDir + "relative.txt");
    q.relative.linear() =
        Eigen::Quaterniond(M.topLeftCorner<3, 3>()).normalized().toRotationMatrix();
    q.relative.translation() = M.topRightCorner<3, 1>();
    return q;
  }();
  return p;
}

void report(benchmark::State& state, const Eigen::Isometry3d& est, bool converged) {
  const Eigen::Isometry3d e = pair().relative.inverse() * est;
  state.counters["error_m"] = e.translation().norm();
  state.counters["error_deg"] = Eigen::AngleAxisd(e.rotation()).angle() * 180.0 / M_PI;
  state.counters["converged"] = converged ? 1.0 : 0.0;
}

Eigen::Isometry3d to_iso(const Eigen::Matrix4f& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Matrix4d d = m.cast<double>();
  T.linear() = Eigen::Quaterniond(d.topLeftCorner<3, 3>()).normalized().toRotationMatrix();
  T.translation() = d.topRightCorner<3, 1>();
  return T;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr grid(const pcl::PointCloud<pcl::PointXYZ>::Ptr& in,
                                         float leaf) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setLeafSize(leaf, leaf, leaf);
  vg.setInputCloud(in);
  vg.filter(*out);
  return out;
}

void BM_OursVoxelMap(benchmark::State& state) {
  const Pair& p = pair();
  fl::RegistrationResult r;
  for (auto _ : state) {
    fl::VoxelMapRegistration reg;
    reg.set_target(p.target);
    r = reg.align(p.source);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  report(state, r.T_target_source, r.converged);
  state.counters["iterations"] = r.iterations;
}

void BM_PclGicp(benchmark::State& state) {
  const Pair& p = pair();
  pcl::PointCloud<pcl::PointXYZ> aligned;
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  bool converged = false;
  for (auto _ : state) {
    const auto src = grid(p.source_pcl, 0.2f);
    const auto tgt = grid(p.target_pcl, 0.2f);
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    gicp.setInputSource(src);
    gicp.setInputTarget(tgt);
    gicp.align(aligned);
    T = gicp.getFinalTransformation();
    converged = gicp.hasConverged();
  }
  report(state, to_iso(T), converged);
}

void BM_PclNdt(benchmark::State& state) {
  const Pair& p = pair();
  pcl::PointCloud<pcl::PointXYZ> aligned;
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  bool converged = false;
  for (auto _ : state) {
    const auto src = grid(p.source_pcl, 0.2f);
    const auto tgt = grid(p.target_pcl, 0.2f);
    pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
    ndt.setResolution(1.0f);
    ndt.setInputSource(src);
    ndt.setInputTarget(tgt);
    ndt.align(aligned);
    T = ndt.getFinalTransformation();
    converged = ndt.hasConverged();
  }
  report(state, to_iso(T), converged);
}

}  // namespace

BENCHMARK(BM_OursVoxelMap)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PclGicp)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PclNdt)->Unit(benchmark::kMillisecond)->MinTime(2.0);

BENCHMARK_MAIN();
