// VoxelMap insert throughput (points/s) and nearest-plane query latency (s_per_query, printed
// with an SI suffix: 150n = 150 ns) on maps of
// 10⁴–10⁶ points, against FAST-LIO2's association on the same points in the same binary: a PCL
// KdTreeFLANN built on the points, 5 nearest neighbours per query and a least-squares plane fit
// (FAST-LIO2 `esti_plane`: solve A·n = −1 by QR, accept when every |nᵀp + 1|/|n| < 0.1 m).
//
// The map: random planar patches (60 points each, 0.1–0.8 m wide, 5 mm noise) filling a box whose
// volume grows with N, so the density stays that of a LiDAR map. Queries: map points moved by 2 cm.
#include <benchmark/benchmark.h>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include <fire_livwo/map/voxel_map.hpp>

namespace fl = fire_livwo;

namespace {

struct Dataset {
  std::vector<fl::MapPoint> points;
  std::vector<Eigen::Vector3d> queries;
};

const Dataset& dataset(std::size_t n) {
  static std::map<std::size_t, Dataset> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Dataset d;
  std::mt19937 rng(42);
  const double side = 10.0 * std::cbrt(static_cast<double>(n) / 1e4);  // 10 m for 10⁴ points
  std::uniform_real_distribution<double> uc(-0.5 * side, 0.5 * side), uh(0.05, 0.4);
  std::normal_distribution<double> g(0.0, 1.0);
  while (d.points.size() < n) {
    const Eigen::Vector3d c(uc(rng), uc(rng), uc(rng));
    const Eigen::Vector3d nrm = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d a = nrm.unitOrthogonal(), b = nrm.cross(a);
    const double ha = uh(rng), hb = uh(rng);
    std::uniform_real_distribution<double> ua(-ha, ha), ub(-hb, hb);
    for (int k = 0; k < 60 && d.points.size() < n; ++k) {
      fl::MapPoint m;
      m.p_G = c + ua(rng) * a + ub(rng) * b + 0.005 * g(rng) * nrm;
      m.cov_G = Eigen::Matrix3d::Identity() * 0.01 * 0.01;
      d.points.push_back(m);
    }
  }
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (int q = 0; q < 10000; ++q) {
    d.queries.push_back(d.points[pick(rng)].p_G +
                        0.02 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  }
  return cache.emplace(n, std::move(d)).first->second;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const Dataset& d) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  c->reserve(d.points.size());
  for (const auto& p : d.points) {
    c->push_back(pcl::PointXYZ(static_cast<float>(p.p_G.x()), static_cast<float>(p.p_G.y()),
                               static_cast<float>(p.p_G.z())));
  }
  return c;
}

void BM_VoxelMapInsert(benchmark::State& state) {
  const Dataset& d = dataset(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    fl::VoxelMap map;
    const fl::InsertResult r = map.insert(d.points);
    benchmark::DoNotOptimize(r.inserted);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(d.points.size()));
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * static_cast<int64_t>(d.points.size())),
      benchmark::Counter::kIsRate);
}

void BM_KdTreeBuild(benchmark::State& state) {
  const Dataset& d = dataset(static_cast<std::size_t>(state.range(0)));
  const auto cloud = to_pcl(d);
  for (auto _ : state) {
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(cloud);
    benchmark::ClobberMemory();
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * static_cast<int64_t>(d.points.size())),
      benchmark::Counter::kIsRate);
}

// The map's planarity rules: 0 = the defaults; 1 = VoxelMap's (absolute λ0 test only, 5 points
// to fit at every layer, layers down to 0.125 m); 2 = the defaults before the rates test
// (noise-relative test, 5 / 10 / 20 points, layers down to 0.125 m). The same query code runs on
// the three maps, which separates the cost of the code from that of the map it builds (fewer,
// surer planes mean more neighbour fallbacks and misses; split voxels mean more nodes visited).
fl::VoxelMapConfig query_config(int64_t rules) {
  fl::VoxelMapConfig c;
  if (rules == 1 || rules == 2) {
    c.max_layer = 2;
    c.min_points_to_fit = 5;
    c.fit_points_growth_per_layer = 2.0;
  }
  if (rules == 1) {
    c.planarity_noise_k = 0.0;
    c.fit_points_growth_per_layer = 1.0;
  }
  return c;
}

void BM_VoxelMapQuery(benchmark::State& state) {
  const Dataset& d = dataset(static_cast<std::size_t>(state.range(0)));
  fl::VoxelMap map(query_config(state.range(1)));
  map.insert(d.points);
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 0.01 * 0.01;
  std::size_t found = 0, neighbor = 0, done = 0;
  for (auto _ : state) {
    for (const auto& q : d.queries) {
      fl::PlaneMatch m;
      const bool ok = map.find_plane(q, cov, m);
      found += ok ? 1 : 0;
      neighbor += ok && m.from_neighbor ? 1 : 0;
      benchmark::DoNotOptimize(m.distance_m);
    }
    done += d.queries.size();
  }
  state.counters["s_per_query"] = benchmark::Counter(
      static_cast<double>(done), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["found_ratio"] = static_cast<double>(found) / static_cast<double>(done);
  // Queries answered from a neighbour voxel (the home voxel had no gated plane).
  state.counters["neighbor_ratio"] = static_cast<double>(neighbor) / static_cast<double>(done);
  const fl::VoxelMapStats st = map.stats();
  state.counters["nodes"] = static_cast<double>(st.nodes);
  state.counters["planes"] = static_cast<double>(st.planes);
  state.SetItemsProcessed(static_cast<int64_t>(done));
}

void BM_KdTree5NNPlaneFit(benchmark::State& state) {
  const Dataset& d = dataset(static_cast<std::size_t>(state.range(0)));
  const auto cloud = to_pcl(d);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> idx(5);
  std::vector<float> d2(5);
  std::size_t found = 0, done = 0;
  for (auto _ : state) {
    for (const auto& q : d.queries) {
      const pcl::PointXYZ p(static_cast<float>(q.x()), static_cast<float>(q.y()),
                            static_cast<float>(q.z()));
      if (tree.nearestKSearch(p, 5, idx, d2) < 5) continue;
      Eigen::Matrix<double, 5, 3> A;
      for (int k = 0; k < 5; ++k) {
        const auto& c = (*cloud)[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
        A.row(k) << c.x, c.y, c.z;
      }
      const Eigen::Vector3d n = A.colPivHouseholderQr().solve(-Eigen::Matrix<double, 5, 1>::Ones());
      const double inv = 1.0 / n.norm();
      bool planar = true;
      for (int k = 0; k < 5; ++k) planar &= std::abs(A.row(k).dot(n) + 1.0) * inv < 0.1;
      const double dist = (n.dot(q) + 1.0) * inv;
      benchmark::DoNotOptimize(dist);
      found += planar ? 1 : 0;
    }
    done += d.queries.size();
  }
  state.counters["s_per_query"] = benchmark::Counter(
      static_cast<double>(done), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["found_ratio"] = static_cast<double>(found) / static_cast<double>(done);
  state.SetItemsProcessed(static_cast<int64_t>(done));
}

}  // namespace

BENCHMARK(BM_VoxelMapInsert)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KdTreeBuild)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoxelMapQuery)
    ->Args({10000, 0})
    ->Args({100000, 0})
    ->Args({1000000, 0})
    ->Args({10000, 1})
    ->Args({100000, 1})
    ->Args({1000000, 1})
    ->Args({10000, 2})
    ->Args({100000, 2})
    ->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KdTree5NNPlaneFit)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
