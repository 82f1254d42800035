// Frame assembly (see frame_assembler.hpp).
#include <fire_livwo/fusion/frame_assembler.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace fire_livwo {

FrameAssembler::FrameAssembler(double max_wait_s, FrameClock clock)
    : max_wait_s_(max_wait_s), clock_(clock) {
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
  if (clock_ == FrameClock::kRadar) {
    ++stats_.ignored_lidar_scans;
    return;
  }
  ++stats_.scans;
  Pending p;
  p.t_end = scan_end(scan);
  p.scan = std::move(scan);
  seen(p.scan.t);
  scans_.push_back(std::move(p));
}

template <typename T>
bool FrameAssembler::accept(detail::SensorQueue<T>& q, T&& x, std::size_t& accepted,
                            std::size_t& late, std::size_t& dropped) {
  if (!std::isfinite(x.t) || x.t < q.last_t) {
    ++dropped;
    return false;
  }
  q.last_t = x.t;
  ++accepted;
  if (x.t <= last_end_) ++late;  // its frame has left: the next one takes it
  seen(x.t);
  q.waiting.push_back(std::move(x));
  return true;
}

void FrameAssembler::add(const RadarScan& scan) { add(RadarScan(scan)); }

void FrameAssembler::add(RadarScan&& scan) {
  const double t = scan.t;
  const bool ok = accept(radar_, std::move(scan), stats_.radar_scans, stats_.late_radar_scans,
                         stats_.dropped_radar_scans);
  // Radar clock: each scan opens its own frame, ending at its stamp (a late one, stamped at or
  // before a released frame's end, only joins the next frame as under the LiDAR clock; a scan at
  // the same stamp as the previous one joins that one's frame).
  const bool after_pending = scans_.empty() || t > scans_.back().t_end;
  if (clock_ == FrameClock::kRadar && ok && t > last_end_ && after_pending) {
    ++stats_.scans;
    Pending p;
    p.scan.t = t;
    p.t_end = t;
    scans_.push_back(std::move(p));
  }
}

void FrameAssembler::add(const Image& image) { add(Image(image)); }

void FrameAssembler::add(Image&& image) {
  accept(images_, std::move(image), stats_.images, stats_.late_images, stats_.dropped_images);
}

void FrameAssembler::add(const WheelTwist& twist) {
  accept(wheel_, WheelTwist(twist), stats_.wheel_twists, stats_.late_wheel_twists,
         stats_.dropped_wheel_twists);
}

void FrameAssembler::add(Measurement&& m) {
  std::visit([this](auto& x) { add(std::move(x)); }, m);
}

void FrameAssembler::take_imu(double t_end, bool covered, Frame& out) {
  out.imu.clear();
  if (covered) {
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
  }
}

template <typename T>
void FrameAssembler::take(detail::SensorQueue<T>& q, double t_begin, double t_end,
                          std::vector<T>& out) {
  out.clear();
  const bool first = !std::isfinite(last_end_);  // no earlier frame: nothing before t_begin
  while (!q.waiting.empty() && q.waiting.front().t <= t_end) {
    if (first && !(q.waiting.front().t > t_begin)) {
      ++stats_.before_first_frame;
    } else {
      out.push_back(std::move(q.waiting.front()));
    }
    q.waiting.pop_front();
  }
}

bool FrameAssembler::next(Frame& out) {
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
  out.t_begin = std::isfinite(last_end_) ? last_end_ : out.scan.t;
  out.imu_covers_end = covered && std::isfinite(t_end);
  take_imu(t_end, out.imu_covers_end, out);
  if (!out.imu_covers_end) ++stats_.uncovered;
  // Comparisons with a NaN t_end are false: such a frame takes no radar, image or wheel data.
  // Under the radar clock the first frame must hold its own scan, stamped at t_begin.
  const bool own_scan_at_begin = clock_ == FrameClock::kRadar && !std::isfinite(last_end_);
  take(radar_, own_scan_at_begin ? std::nextafter(out.t_begin, -1e300) : out.t_begin, t_end,
       out.radar);
  take(images_, out.t_begin, t_end, out.images);
  take(wheel_, out.t_begin, t_end, out.wheel);
  if (std::isfinite(t_end) && !wheel_.waiting.empty()) out.wheel.push_back(wheel_.waiting.front());
  if (std::isfinite(t_end)) last_end_ = std::max(last_end_, t_end);
  scans_.pop_front();
  ++stats_.frames;
  return true;
}

}  // namespace fire_livwo
