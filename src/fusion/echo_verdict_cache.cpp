// Shared echo verdicts (see echo_verdict_cache.hpp).
#include <fire_livwo/fusion/echo_verdict_cache.hpp>

#include <cstring>

namespace fire_livwo {

namespace {
// One 64-bit word into the running hash (multiply–xorshift; every input bit reaches every
// output bit within two words).
inline std::uint64_t mix(std::uint64_t h, std::uint64_t w) {
  h ^= w + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  h *= 0xFF51AFD7ED558CCDULL;
  return h ^ (h >> 32);
}
inline std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
}  // namespace

EchoVerdictCache::EchoVerdictCache(const LidarEchoFilterConfig& config,
                                   const LidarNoiseModel& noise, std::size_t capacity)
    : config_(config), noise_(noise), capacity_(capacity < 1 ? 1 : capacity) {}

// serves() compares every member of both: a member added to either must be compared there too.
static_assert(sizeof(void*) != 8 ||
                  (sizeof(LidarEchoFilterConfig) == 48 && sizeof(LidarNoiseModel) == 16),
              "LidarEchoFilterConfig or LidarNoiseModel changed: compare the new member in "
              "EchoVerdictCache::serves(), then update the sizes here");

bool EchoVerdictCache::serves(const LidarEchoFilterConfig& c, const LidarNoiseModel& n) const {
  const LidarEchoFilterConfig& a = config_;
  return a.enabled == c.enabled && a.max_range_m == c.max_range_m && a.window == c.window &&
         a.min_support == c.min_support && a.rescue_window == c.rescue_window &&
         a.rescue_min_support == c.rescue_min_support && a.tolerance_sigma == c.tolerance_sigma &&
         a.max_track_step_deg == c.max_track_step_deg && noise_.range_sigma_m == n.range_sigma_m &&
         noise_.bearing_sigma_deg == n.bearing_sigma_deg;
}

std::uint64_t EchoVerdictCache::fingerprint(const std::vector<Eigen::Vector3d>& points,
                                            const std::vector<std::uint16_t>& rings) {
  std::uint64_t h = mix(0x243F6A8885A308D3ULL, points.size());
  h = mix(h, rings.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    h = mix(h, bits(p.x()));
    h = mix(h, bits(p.y()));
    h = mix(h, bits(p.z()));
    if (i < rings.size()) h = mix(h, rings[i]);
  }
  return h;
}

std::shared_ptr<const EchoVerdict> EchoVerdictCache::find(std::uint64_t key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = verdicts_.find(key);
  if (it == verdicts_.end()) return nullptr;
  ++stats_.reused;
  return it->second;
}

void EchoVerdictCache::insert(std::uint64_t key, std::shared_ptr<const EchoVerdict> verdict) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!verdict || !verdicts_.emplace(key, std::move(verdict)).second) return;
  ++stats_.computed;
  order_.push_back(key);
  while (order_.size() > capacity_) {
    verdicts_.erase(order_.front());
    order_.pop_front();
  }
}

EchoVerdictCacheStats EchoVerdictCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace fire_livwo
