// Frame assembly (see frame_assembler.hpp).
#include <fire_livwo/fusion/frame_assembler.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace fire_livwo {

FrameAssembler::FrameAssembler(double max_wait_s) : max_wait_s_(max_wait_s) {
  if (!(max_wait_s > 0.0) || !std::isfinite(max_wait_s)) {
    throw std::invalid_argument("FrameAssembler: max_wait_s must be finite and > 0, got " +
                                std::to_string(max_wait_s));
  }
}

double FrameAssembler::scan_end(const LidarScan& scan) {
  float last = 0.0f;
  for (const LidarPoint& p : scan.points) {
    if (std::isfinite(p.time_offset) && p.time_offset > last) last = p.time_offset;
  }
  return scan.t + static_cast<double>(last);
}

void FrameAssembler::seen(double t) {
  if (std::isfinite(t)) newest_stamp_ = std::max(newest_stamp_, t);
}

void FrameAssembler::add(const ImuSample& s) {
  ++stats_.imu_samples;
  imu_.push_back(s);
  if (std::isfinite(s.t)) newest_imu_ = std::max(newest_imu_, s.t);
  seen(s.t);
}

void FrameAssembler::add(const LidarScan& scan) { add(LidarScan(scan)); }

void FrameAssembler::add(LidarScan&& scan) {
  ++stats_.scans;
  Pending p;
  p.t_end = scan_end(scan);
  p.scan = std::move(scan);
  seen(p.scan.t);
  scans_.push_back(std::move(p));
}

void FrameAssembler::add(Measurement&& m) {
  if (auto* imu = std::get_if<ImuSample>(&m)) {
    add(*imu);
  } else if (auto* scan = std::get_if<LidarScan>(&m)) {
    add(std::move(*scan));
  } else {
    ++stats_.other;
    seen(stamp_of(m));
  }
}

bool FrameAssembler::next(LioFrame& out) {
  if (scans_.empty()) return false;
  Pending& front = scans_.front();
  const double t_end = front.t_end;
  const bool covered = newest_imu_ >= t_end;
  // A scan with a non-finite stamp can never be covered: release it at once (the odometry
  // reports it).
  const bool stale = !std::isfinite(t_end) || newest_stamp_ - t_end > max_wait_s_;
  if (!covered && !finished_ && !stale) return false;

  out.scan = std::move(front.scan);
  out.t_end = t_end;
  out.imu.clear();
  out.imu_covers_end = covered && std::isfinite(t_end);
  if (out.imu_covers_end) {
    // Every sample up to and including the first one at or after t_end (arrival order).
    while (!imu_.empty()) {
      const ImuSample s = imu_.front();
      imu_.pop_front();
      out.imu.push_back(s);
      if (s.t >= t_end) break;
    }
  } else {
    while (!imu_.empty() && !(imu_.front().t > t_end)) {
      out.imu.push_back(imu_.front());
      imu_.pop_front();
    }
    ++stats_.uncovered;
  }
  scans_.pop_front();
  ++stats_.frames;
  return true;
}

}  // namespace fire_livwo
