#pragma once
/// @file A radar driver's point cloud → RadarScan through a per-sensor field mapping: which field
/// holds the Doppler, which the power / SNR / intensity, and the sign the driver gives the
/// Doppler. The library's RadarScan always holds the range rate (positive receding, see
/// docs/conventions.md), so a driver publishing the other sign is flipped here, once.
///
/// Known layouts (../shared/REFERENCES.md): TI mmWave `x y z intensity velocity`; rio
/// `x y z snr_db noise_db v_doppler_mps`; Oculii Eagle `Doppler Power Range Alpha Beta` (with x y
/// z); Continental ARS548 drivers `azimuth elevation range velocity rcs` (+ their σ fields, no
/// x y z: the spherical layout below); this library's own bags `x y z doppler power`.

#include <string>

#include <fire_livwo/sensors/calibration.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>
#include <fire_livwo/sensors/radar_scan.hpp>

namespace fire_livwo {

/// Unit of the angle fields of a spherical layout.
enum class AngleUnit { kRadian, kDegree };

/// Which fields of a radar cloud mean what.
struct RadarFieldMapping {
  std::string x = "x";  ///< position fields [m] in the radar frame R
  std::string y = "y";  ///< (see x)
  std::string z = "z";  ///< (see x)
  /// Range field [m] of a SPHERICAL layout (radars that publish no x y z); "" (default): the
  /// Cartesian x y z above. Set, the position is x = r·cos(el)·cos(az), y = r·cos(el)·sin(az),
  /// z = r·sin(el): azimuth about z from x towards y, elevation from the x–y plane towards z
  /// (R is x forward, y left, z up, docs/conventions.md), and x, y, z are not read.
  std::string range;
  std::string azimuth = "azimuth";            ///< azimuth field of the spherical layout
  std::string elevation = "elevation";        ///< elevation field of the spherical layout
  AngleUnit angle_unit = AngleUnit::kRadian;  ///< unit of azimuth and elevation
  /// True for the spherical layout (`range` set).
  bool spherical() const { return !range.empty(); }
  std::string doppler = "doppler";  ///< Doppler field [m/s] (required in every cloud)
  std::string power;                ///< power / SNR / intensity field [dB]; "" = none
  DopplerSign doppler_sign = DopplerSign::kRangeRate;  ///< sign convention of `doppler`
};

/// Decodes `cloud` into `scan` (stamp = cloud.t). Values are taken as published: NaN / Inf
/// points pass through (preprocessing drops and counts them).
/// @param what names the message in errors, e.g. "topic '/radar' record time 12.3 s"
/// @throws std::invalid_argument naming the message and the reason when the layout is
///         inconsistent, or a mapped field is missing (listing the fields the cloud has) or is
///         not a scalar of a known type.
void decode_radar_cloud(const PointCloudMessage& cloud, const RadarFieldMapping& mapping,
                        RadarScan& scan, const std::string& what = "radar cloud");

}  // namespace fire_livwo
