#pragma once
/// @file One radar's front end, one stage a line: driver cloud → field mapping → scan filter →
/// ego velocity (RANSAC + LS, static inliers flagged). The radar channel of the odometry and the
/// `fire_livwo ego-velocity` tool both run it.

#include <string>
#include <utility>

#include <fire_livwo/radar/ego_velocity_estimator.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>
#include <fire_livwo/radar/radar_scan_filter.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>

namespace fire_livwo {

/// A processed scan: the filtered points and their ego velocity (inlier flags index `scan`).
struct RadarFrontEndOutput {
  RadarScan scan;            ///< points that passed the filter, range rate positive receding
  EgoVelocityResult ego;     ///< ego velocity of the radar in R, inlier flags per point of scan
  RadarFilterCounts counts;  ///< what the filter dropped
};

/// Field mapping, filter and ego-velocity estimator of one radar. Holds buffers reused across
/// scans: one instance per thread.
class RadarFrontEnd {
 public:
  /// @throws std::invalid_argument for an invalid filter or estimator configuration.
  RadarFrontEnd(RadarFieldMapping fields, const RadarFilterConfig& filter,
                const EgoVelocityConfig& ego)
      : fields_(std::move(fields)), filter_(filter), estimator_(ego) {
    validate(filter_);
  }

  /// Processes a driver cloud. @throws std::invalid_argument naming `what` and the problem when
  /// the cloud does not decode (see decode_radar_cloud()).
  void process(const PointCloudMessage& cloud, RadarFrontEndOutput& out,
               const std::string& what = "radar cloud") {
    decode_radar_cloud(cloud, fields_, raw_, what);
    process(raw_, out);
  }
  /// Processes an already decoded scan (range rate positive receding).
  void process(const RadarScan& scan, RadarFrontEndOutput& out) {
    out.counts = filter_radar_scan(scan, filter_, !fields_.power.empty(), out.scan);
    estimator_.estimate(out.scan, out.ego);
  }

  /// The field mapping.
  [[nodiscard]] const RadarFieldMapping& fields() const { return fields_; }
  /// The filter thresholds.
  [[nodiscard]] const RadarFilterConfig& filter() const { return filter_; }
  /// The estimator.
  [[nodiscard]] const EgoVelocityEstimator& estimator() const { return estimator_; }

 private:
  RadarFieldMapping fields_;
  RadarFilterConfig filter_;
  EgoVelocityEstimator estimator_;
  RadarScan raw_;
};

}  // namespace fire_livwo
