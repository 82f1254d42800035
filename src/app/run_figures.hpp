#pragma once
/// @file The report of `fire_livwo run` as PNG figures, drawn with OpenCV (no Python at run time):
///  - trajectory.png: the top view (x–y, equal scale) of the estimate against the ground truth,
///    and x(t), y(t) beside it (the paper's Fig. 6); start ○ and failure × marked;
///  - degeneracy.png: O_G against the path position s (time without ground truth) with its
///    threshold, O_V with its threshold when a camera was read, the intervals of every
///    non-nominal mode shaded and labelled (Figs. 7 and 8), the simulator's truth (degenerate
///    geometry, smoke) as dark bars along the bottom of the O_G and O_V panels, and the tracking
///    state as a strip;
///  - trajectories.png (`--modes`): every mode's top view and x(t) over the truth.
/// A failed run is drawn up to its failure, the failure marked. Non-finite values are skipped
/// (a line breaks there); a run without a single plottable frame gives a figure that says so and
/// a note. The output is deterministic (no anti-aliasing on the data, fixed layout).
///
/// The header needs no OpenCV: the axes a figure used come back as plain numbers, so that a
/// caller (or a test) can project a data point to its pixel.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <fire_livwo/eval/boundary_score.hpp>

namespace fire_livwo::app {

/// One frame as the figures see it (a subset of a frames.csv row).
struct FigureFrame {
  double t = 0.0;                                       ///< stamp [s]
  double s = std::numeric_limits<double>::quiet_NaN();  ///< path position [m] (NaN: no truth)
  /// Estimated position p_G_I [m].
  Eigen::Vector3d p = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// True position [m] (NaN without ground truth).
  Eigen::Vector3d p_true = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::string mode;                                       ///< mode in force ("base", "livw", ...)
  std::string tracking;                                   ///< "tracking", "degraded" or "lost"
  double o_g = std::numeric_limits<double>::quiet_NaN();  ///< O_G (eq. 23), NaN when not evaluated
  double o_g_threshold = std::numeric_limits<double>::quiet_NaN();  ///< its threshold
  double o_v = std::numeric_limits<double>::quiet_NaN();  ///< O_V (eq. 17), NaN without an image
  int d_g = 0;                                            ///< D_G after hysteresis
  int d_v = 0;  ///< D_V after the policy's hysteresis (as d_g)
};

/// One run of one mode, as the figures see it.
struct FigureRun {
  std::string mode;                 ///< the run's mode ("full", "lio", ...)
  std::string source;               ///< "scenario mine", "bag FILE"
  std::vector<FigureFrame> frames;  ///< in time order
  bool failed = false;              ///< the failure criterion fired
  double failure_t = std::numeric_limits<double>::quiet_NaN();  ///< when [s]
  std::string failure_reason;                                   ///< why
  double avg_err_m = std::numeric_limits<double>::quiet_NaN();  ///< AvgErr (legend), NaN: none
  double o_v_threshold = 0.4;  ///< the policy's O_V threshold (paper: 0.4)
  /// The simulator's truth through the policy's band (switch_score.hpp), against s: where the
  /// ideal geometry is degenerate, and where the camera's true mean transmittance is degraded.
  /// Empty without conditions.csv (a bag, or no camera); drawn only against s.
  std::vector<PathInterval> truth_degenerate;
  std::vector<PathInterval> truth_smoke;
};

/// A stretch of the run in one mode.
struct ModeInterval {
  std::string mode;                                           ///< mode in force
  double t_start = 0.0, t_end = 0.0;                          ///< [s]
  double s_start = std::numeric_limits<double>::quiet_NaN();  ///< path position [m]
  double s_end = std::numeric_limits<double>::quiet_NaN();    ///< [m]
  std::size_t first = 0;                                      ///< index of its first frame
  std::size_t frames = 0;                                     ///< frames in it
};

/// The run's frames cut into stretches of one mode each: an interval ends where the next one
/// begins (the last one at the last frame). Empty for no frames.
std::vector<ModeInterval> mode_intervals(const std::vector<FigureFrame>& frames);

/// The mode the adaptive system falls back to when nothing is degenerate (not shaded): `base`
/// when the run was ever in it, else `lio`, else the mode of the most frames. "" for no frames.
std::string nominal_mode(const std::vector<FigureFrame>& frames);

/// A colour as OpenCV stores it.
struct Bgr {
  std::uint8_t b = 0, g = 0, r = 0;
  bool operator==(const Bgr& o) const { return b == o.b && g == o.g && r == o.r; }
  bool operator!=(const Bgr& o) const { return !(*this == o); }
};

/// Colours of the figures (tests look for them in the plot area).
struct FigureColours {
  static constexpr Bgr kTruth{0, 0, 0};           ///< ground truth (black)
  static constexpr Bgr kEstimate{180, 119, 31};   ///< a single run's estimate (blue)
  static constexpr Bgr kOg{180, 119, 31};         ///< O_G (blue)
  static constexpr Bgr kOv{44, 160, 44};          ///< O_V (green)
  static constexpr Bgr kThreshold{40, 39, 214};   ///< threshold lines (red, dashed)
  static constexpr Bgr kFailure{40, 39, 214};     ///< failure × (red)
  static constexpr Bgr kDegraded{14, 127, 255};   ///< tracking strip: degraded (orange)
  static constexpr Bgr kLost{40, 39, 214};        ///< tracking strip: lost (red)
  static constexpr Bgr kTracking{200, 230, 200};  ///< tracking strip: tracking (pale green)
  static constexpr Bgr kTruthBar{80, 80, 80};     ///< the simulator's truth intervals (dark grey)
};

/// A mode's line colour in trajectories.png (fixed per name).
Bgr mode_colour(const std::string& mode);
/// The light fill of a mode's shaded intervals in degeneracy.png (fixed per name).
Bgr mode_shade(const std::string& mode);

/// One plot area and its data ranges.
struct PlotAxes {
  int left = 0, top = 0, width = 0, height = 0;  ///< the plot area [px]
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  bool log_y = false;  ///< y in decades (O_G)
  /// True when the axes were drawn.
  bool valid() const { return width > 0 && height > 0; }
  /// Pixel column of a data x (may lie outside the area).
  double px_x(double x) const;
  /// Pixel row of a data y (may lie outside the area).
  double px_y(double y) const;
};

/// What trajectory.png / trajectories.png drew where.
struct TrajectoryFigure {
  PlotAxes top_view;  ///< x–y [m], equal scale
  PlotAxes x_t;       ///< x(t)
  PlotAxes y_t;       ///< y(t)
  std::string note;   ///< "" or why nothing (or not everything) was plotted
};

/// What degeneracy.png drew where.
struct DegeneracyFigure {
  PlotAxes o_g;                      ///< O_G against s (or t), log scale
  PlotAxes o_v;                      ///< O_V against s (or t); !valid() without a camera
  PlotAxes tracking;                 ///< the tracking strip (same x)
  bool against_s = true;             ///< x is the path position (else time)
  std::vector<ModeInterval> shaded;  ///< the intervals shaded (non-nominal modes)
  int truth_bars = 0;                ///< truth intervals drawn (both panels)
  std::string note;                  ///< "" or why nothing was plotted
};

/// Figure size [px].
constexpr int kFigureWidth = 1400;
constexpr int kFigureHeight = 900;

/// trajectory.png of one run. Throws std::runtime_error when the file cannot be written.
TrajectoryFigure write_trajectory_png(const std::string& path, const FigureRun& run);
/// trajectories.png: every run's estimate in its mode's colour over the (first run's) truth.
TrajectoryFigure write_trajectories_png(const std::string& path,
                                        const std::vector<FigureRun>& runs);
/// degeneracy.png of one run.
DegeneracyFigure write_degeneracy_png(const std::string& path, const FigureRun& run);

}  // namespace fire_livwo::app
