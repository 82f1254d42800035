#pragma once
/// @file The echo filter's verdicts, shared by odometries that read the same stream.
///
/// `fire_livwo run --modes` runs up to eight odometries on one stream, and each LiDAR channel
/// ran the smoke-echo filter (lidar_echo_filter.hpp) on the same scan: ≈ 12 % of a LiDAR-only
/// mode's frame, the same verdict computed seven times. The verdict depends only on the points
/// that reach the filter and on its configuration, so the first channel to reach a scan
/// computes it and stores it here, and the others take it.
///
/// A verdict is found by a 64-bit fingerprint of the filter's input (every coordinate's and
/// every ring index's bits, and their count), never by the stamp alone: a scan repeated with
/// the same stamp but other points (a corrupted bag) is filtered anew. The cache holds the last
/// `capacity` verdicts (first in, first out): a mode that fell further behind recomputes, with
/// the same result. Thread-safe.

#include <fire_livwo/fusion/lidar_echo_filter.hpp>
#include <fire_livwo/map/point_noise.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace fire_livwo {

/// What LidarEchoFilter::apply() decided for one scan.
struct EchoVerdict {
  std::vector<std::uint8_t> keep;  ///< 1 keep, 0 echo, per input point
  std::size_t echoes = 0;          ///< points marked 0
  bool skipped = false;            ///< the scan was not in track order (all kept)
};

/// Counts of an EchoVerdictCache.
struct EchoVerdictCacheStats {
  std::size_t computed = 0;  ///< verdicts stored (a channel ran the filter)
  std::size_t reused = 0;    ///< verdicts handed out again
};

/// Bounded, thread-safe store of echo verdicts for one filter configuration.
class EchoVerdictCache {
 public:
  /// @param config   the filter configuration every user of this cache runs (validated)
  /// @param noise    the LiDAR noise model the filter's tolerance comes from
  /// @param capacity verdicts kept (≥ 1; 512 scans are ≈ 5 MB at 10 000 points)
  EchoVerdictCache(const LidarEchoFilterConfig& config, const LidarNoiseModel& noise,
                   std::size_t capacity = 512);

  /// Whether a filter with this configuration gives the verdicts stored here.
  bool serves(const LidarEchoFilterConfig& config, const LidarNoiseModel& noise) const;

  /// The fingerprint of a filter input (`points` and `rings` as LidarEchoFilter::apply takes them).
  static std::uint64_t fingerprint(const std::vector<Eigen::Vector3d>& points,
                                   const std::vector<std::uint16_t>& rings);

  /// The stored verdict for `key`, or null.
  std::shared_ptr<const EchoVerdict> find(std::uint64_t key);
  /// Stores a verdict (a second verdict for the same key keeps the first).
  void insert(std::uint64_t key, std::shared_ptr<const EchoVerdict> verdict);

  EchoVerdictCacheStats stats() const;

 private:
  LidarEchoFilterConfig config_;
  LidarNoiseModel noise_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::unordered_map<std::uint64_t, std::shared_ptr<const EchoVerdict>> verdicts_;
  std::deque<std::uint64_t> order_;  // insertion order (eviction)
  EchoVerdictCacheStats stats_;
};

}  // namespace fire_livwo
