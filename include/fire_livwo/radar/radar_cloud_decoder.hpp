#pragma once
/// @file A radar driver's point cloud → RadarScan through a per-sensor field mapping: which field
/// holds the Doppler, which the power / SNR / intensity, and the sign the driver gives the
/// Doppler. The library's RadarScan always holds the range rate (positive receding, see
/// docs/conventions.md), so a driver publishing the other sign is flipped here, once.
///
/// Known layouts (../shared/REFERENCES.md): TI mmWave `x y z intensity velocity`; rio
/// `x y z snr_db noise_db v_doppler_mps`; Oculii Eagle `Doppler Power Range Alpha Beta` (with x y
/// z); this library's own bags `x y z doppler power`.

#include <string>

#include <fire_livwo/sensors/calibration.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>
#include <fire_livwo/sensors/radar_scan.hpp>

namespace fire_livwo {

/// Which fields of a radar cloud mean what.
struct RadarFieldMapping {
  std::string x = "x";              ///< position fields [m] in the radar frame R
  std::string y = "y";              ///< (see x)
  std::string z = "z";              ///< (see x)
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
