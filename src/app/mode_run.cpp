// One mode's pipeline in `fire_livwo run` (see mode_run.hpp).
#include "mode_run.hpp"

#include <chrono>
#include <cstdio>
#include <utility>

#include <fire_livwo/fusion/echo_verdict_cache.hpp>
#include <fire_livwo/fusion/frame_assembler.hpp>
#ifdef FIRE_LIVWO_HAVE_LIV
#include <fire_livwo/fusion/full_odometry.hpp>
#include <fire_livwo/fusion/liv_odometry.hpp>
#endif
#include <fire_livwo/fusion/lio_odometry.hpp>
#include <fire_livwo/fusion/liw_odometry.hpp>
#include <fire_livwo/fusion/radar_odometry.hpp>
#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/csv_io.hpp>
#include <fire_livwo/io/tum_io.hpp>
#include <fire_livwo/map/pcd_io.hpp>

#include "command_registry.hpp"
#include "switch_score.hpp"

namespace fire_livwo {
class ColourMap;
}

namespace fire_livwo::app {
namespace {

namespace fs = std::filesystem;

template <class State>
void print_radar(const DopplerChannel<State>& doppler, const RadarPointChannel<State>& points,
                 const RunSource& source) {
  const RadarFrontEndStats& fe = doppler.front_end().stats();
  const DopplerChannelStats& ds = doppler.stats();
  const RadarPointChannelStats& ps = points.stats();
  std::printf(
      "radar           %zu scans (%zu moving, %zu zero velocity, %zu without ego velocity), "
      "%zu non-static points dropped\n",
      fe.scans, fe.moving, fe.zero_velocity, fe.rejected, fe.outliers);
  std::printf(
      "doppler         %zu scans used (%zu as zero velocity), %zu gated, %zu rows; %zu points "
      "gated\n",
      ds.scans_used, ds.zero_velocity_used, ds.scans_gated, ds.points_used, ds.points_gated);
  std::printf(
      "radar geometry  %zu frames constrained, %zu too few matches, %zu points in the map\n",
      ps.frames_used, ps.frames_too_few, ps.points_inserted);
  if (source.radar_clouds_rejected() > 0) {
    std::printf("radar input     %zu clouds rejected; first: %s\n", source.radar_clouds_rejected(),
                source.radar_problem().c_str());
  }
  if (const RadarBagReport* rep = source.radar_bag_report()) {
    std::printf("radar bag       %zu clouds, %zu triggers, %zu without a stamp, %zu malformed\n",
                rep->clouds, rep->triggers, rep->skipped_no_stamp, rep->skipped_malformed);
  }
}

void print_wheel(const WheelChannelStats& ws, const std::string& mode) {
  if (ws.frames_with_twist == 0) {
    std::fprintf(stderr, "warning: --mode %s read no wheel twist (topic %s): ran as LIO\n",
                 mode.c_str(), BagTopics{}.wheel.c_str());
  }
  std::printf(
      "wheel           %zu frames with a twist (%zu interpolated, %zu at own stamp), "
      "%zu gated, %zu stale, %zu non-finite\n",
      ws.frames_with_twist, ws.interpolated, ws.at_own_stamp, ws.gated, ws.stale, ws.non_finite);
}

#ifdef FIRE_LIVWO_HAVE_LIV
template <class State>
void print_camera(const CameraChannel<State>& cam, const std::string& mode) {
  const CameraChannelStats& s = cam.stats();
  const VisualMapStats& m = cam.map_stats();
  if (s.images == 0) {
    std::fprintf(stderr, "warning: --mode %s read no image (topic %s): ran without the camera\n",
                 mode.c_str(), BagTopics{}.camera.c_str());
  }
  std::printf(
      "camera          %zu images: %zu updates (%.0f patches each), %zu refused, %zu too few "
      "patches, %zu gated; D_V = 1 in %zu\n",
      s.images, s.updates,
      s.updates > 0 ? static_cast<double>(s.patches_used) / static_cast<double>(s.updates) : 0.0,
      s.bad_images, s.few_patches, s.gated, s.degenerate);
  std::printf(
      "visual map      %zu points (%zu LiDAR, %zu radar), %zu observations, %zu converged\n",
      m.points_created, m.lidar_points_created, m.radar_points_created, m.observations_added,
      m.points_converged);
  if (!s.first_bad_reason.empty()) {
    std::printf("camera input    first refused image: %s\n", s.first_bad_reason.c_str());
  }
  const ColourMap& cm = cam.colour_map();
  if (cm.config().enabled) {
    const ColourMapStats& c = cm.stats();
    std::printf(
        "coloured map    %zu points from %zu images (%zu colour samples; %zu points out of view, "
        "%zu occluded, %zu beyond max_cells) in map_coloured.pcd\n",
        cm.size(), c.images, c.coloured, c.not_in_view, c.occluded, c.cells_refused);
  }
}
#endif

/// The part of a pipeline that depends on the odometry's type.
class Pipeline {
 public:
  virtual ~Pipeline() = default;
  virtual void process(const LioFrame& frame, RunRecorder& recorder, const FrameHook& hook) = 0;
  virtual bool initialised() const = 0;
  virtual const VoxelMap& map() const = 0;
  virtual void print_channels(const std::string& mode, const RunSource& source) const = 0;
  /// The coloured map of the modes with a camera (nullptr for the others or when disabled).
  virtual const ColourMap* colour_map() const = 0;
};

template <class Odo>
class PipelineOf : public Pipeline {
 public:
  template <class... Args>
  explicit PipelineOf(Args&&... args) : odometry_(std::forward<Args>(args)...) {}
  void process(const LioFrame& frame, RunRecorder& recorder, const FrameHook& hook) override {
    const auto r = odometry_.process(frame);
    recorder.record(r);
    if (hook) hook(frame_output_of(r, frame, recorder));
  }
  bool initialised() const override { return odometry_.initialised(); }
  const VoxelMap& map() const override { return odometry_.map(); }
  void print_channels(const std::string& mode, const RunSource& source) const override {
    if constexpr (std::is_same_v<Odo, RioOdometry> || std::is_same_v<Odo, LivrOdometry>) {
      print_radar(odometry_.doppler(), odometry_.radar_points(), source);
    } else if constexpr (std::is_same_v<Odo, LiwOdometry>) {
      print_wheel(odometry_.wheel_stats(), mode);
#ifdef FIRE_LIVWO_HAVE_LIV
    } else if constexpr (std::is_same_v<Odo, LivOdometry>) {
      (void)source;
      print_camera(odometry_.camera(), mode);
    } else if constexpr (std::is_same_v<Odo, FullOdometry>) {
      print_radar(odometry_.doppler(), odometry_.radar_points(), source);
      print_wheel(odometry_.wheel_stats(), mode);
      print_camera(odometry_.camera(), mode);
#endif
    } else {
      (void)mode, (void)source;
    }
  }
  const ColourMap* colour_map() const override {
#ifdef FIRE_LIVWO_HAVE_LIV
    if constexpr (std::is_same_v<Odo, LivOdometry> || std::is_same_v<Odo, FullOdometry>) {
      const ColourMap& m = odometry_.camera().colour_map();
      return m.config().enabled ? &m : nullptr;
    }
#endif
    return nullptr;
  }
  Odo& odometry() { return odometry_; }

 private:
  Odo odometry_;
};

template <class Odo, class... Args>
std::unique_ptr<Pipeline> make_pipeline(const GroundTruth& gt, Args&&... args) {
  auto p = std::make_unique<PipelineOf<Odo>>(std::forward<Args>(args)...);
  if (gt.available()) {
    p->odometry().set_initial_pose(
        Pose{gt.poses.front().q_G_I.toRotationMatrix(), gt.poses.front().p_G_I});
  }
  return p;
}

}  // namespace

struct ModeRun::Impl {
  Impl(const std::string& m, const RunOptions& o, const RunSource& s,
       std::shared_ptr<EchoVerdictCache> shared_echo)
      : mode(m),
        options(o),
        source(s),
        config(odometry_config_for(s.calibration, o, m, s.radar_config)),
        // The radar–inertial odometry's frames are the radar scans.
        assembler(1.0, m == "rio" ? FrameClock::kRadar : FrameClock::kLidar),
        recorder(s.truth, o.failure),
        t_start(std::chrono::steady_clock::now()) {
    if (shared_echo && shared_echo->serves(config.lidar.echo_filter, config.lidar.noise)) {
      config.lidar.shared_echo_verdicts = std::move(shared_echo);
    }
    const Calibration& cal = s.calibration;
    const Pose T_I_L{cal.T_I_L.linear(), cal.T_I_L.translation()};
    const RadarMounting radar_mount{cal.T_I_R.linear(), cal.T_I_R.translation()};
    const WheelMounting wheel_mount{cal.R_I_W, cal.p_I_W, cal.wheel_scale};
#ifdef FIRE_LIVWO_HAVE_LIV
    CameraRig rig;
    rig.intrinsics = cal.camera;
    rig.T_I_C = Pose{cal.T_I_C.linear(), cal.T_I_C.translation()};
    rig.T_I_L = T_I_L;
#endif
    if (m == "rio") {
      pipeline = make_pipeline<RioOdometry>(s.truth, config, radar_mount);
    } else if (m == "livr") {
      pipeline = make_pipeline<LivrOdometry>(s.truth, config, T_I_L, radar_mount);
#ifdef FIRE_LIVWO_HAVE_LIV
    } else if (uses_full_system(m)) {
      pipeline = make_pipeline<FullOdometry>(s.truth, config, camera_config_for(o),
                                             FullRig{rig, radar_mount, wheel_mount});
    } else if (uses_camera(m)) {
      pipeline = make_pipeline<LivOdometry>(s.truth, config, camera_config_for(o), rig);
#endif
    } else if (uses_wheel(m)) {
      pipeline = make_pipeline<LiwOdometry>(s.truth, config, T_I_L, wheel_mount);
    } else {
      pipeline = make_pipeline<LioOdometry>(s.truth, config, T_I_L);
    }
  }

  std::string mode;
  RunOptions options;
  const RunSource& source;
  LioConfig config;
  FrameAssembler assembler;
  RunRecorder recorder;
  std::unique_ptr<Pipeline> pipeline;
  LioFrame frame;
  FrameHook hook;
  bool stopped = false;  // failed, and not continuing after the failure
  std::chrono::steady_clock::time_point t_start;
  double wall_s = 0.0;
  std::optional<BoundaryScore> visual_boundaries;     // after finish(): D_V against the truth
  std::optional<BoundaryScore> geometric_boundaries;  // after finish(): D_G against the truth
};

ModeRun::ModeRun(const std::string& mode, const RunOptions& options, const RunSource& source,
                 std::shared_ptr<EchoVerdictCache> shared_echo_verdicts)
    : impl_(std::make_unique<Impl>(mode, options, source, std::move(shared_echo_verdicts))) {}

ModeRun::~ModeRun() = default;

const std::string& ModeRun::mode() const { return impl_->mode; }

const RunRecorder& ModeRun::recorder() const { return impl_->recorder; }

void ModeRun::set_frame_hook(FrameHook hook) { impl_->hook = std::move(hook); }

const VoxelMap& ModeRun::map() const { return impl_->pipeline->map(); }

bool ModeRun::stopped() const { return impl_->stopped; }

void ModeRun::add(Measurement m) {
  Impl& r = *impl_;
  if (r.stopped) return;
  r.assembler.add(std::move(m));
  process_ready_frames();
}

void ModeRun::process_ready_frames() {
  Impl& r = *impl_;
  while (!r.stopped && r.assembler.next(r.frame)) {
    r.pipeline->process(r.frame, r.recorder, r.hook);
    r.stopped = r.recorder.failed() && !r.options.continue_after_failure;
  }
}

void ModeRun::finish() {
  Impl& r = *impl_;
  r.assembler.finish();
  process_ready_frames();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.t_start).count();

  const FrameAssemblerStats& as = r.assembler.stats();
  const RunSource& source = r.source;
  if (as.imu_samples == 0) {
    throw CommandError(source.description + ": no IMU samples (topic " + BagTopics{}.imu +
                       "): the odometry needs the IMU");
  }
  if (as.scans == 0) {
    const bool radar_clock = r.assembler.clock() == FrameClock::kRadar;
    const std::string topic = !radar_clock          ? BagTopics{}.lidar
                              : source.radar_config ? source.radar_config->bag.radar_topic
                                                    : BagTopics{}.radar;
    std::string why = source.description + (radar_clock ? ": no radar scans" : ": no LiDAR scans") +
                      " (topic " + topic + ")";
    if (!source.radar_problem().empty()) why += "; first rejected cloud: " + source.radar_problem();
    throw CommandError(why);
  }
  if (!r.pipeline->initialised()) {
    throw CommandError(source.description +
                       ": the IMU never stood still long enough to initialise (" +
                       std::to_string(r.config.initializer.window_samples) + " samples)");
  }
  r.recorder.evaluate();
  const FigureRun run = figure_run();
  r.visual_boundaries = visual_boundary_score(
      run, source.conditions(), r.config.policy.o_v_threshold, r.config.policy.hysteresis);
  r.geometric_boundaries =
      geometric_boundary_score(run, source.conditions(), r.config.policy.hysteresis);
}

void ModeRun::write_outputs(const fs::path& dir) const {
  const Impl& r = *impl_;
  write_tum((dir / "trajectory.tum").string(), r.recorder.estimate());
  if (r.source.simulated()) write_tum((dir / "ground_truth.tum").string(), r.source.truth.poses);
  save_map_pcd((dir / "map.pcd").string(), r.pipeline->map());
#ifdef FIRE_LIVWO_HAVE_LIV
  if (const ColourMap* coloured = r.pipeline->colour_map()) {
    write_coloured_pcd((dir / "map_coloured.pcd").string(), coloured->points());
  }
#endif
  r.recorder.write_frames_csv((dir / "frames.csv").string());
  const VoxelMapStats ms = r.pipeline->map().stats();
  const std::optional<BoundaryScore>&vb = r.visual_boundaries, &gb = r.geometric_boundaries;
  r.recorder.write_summary_json(
      (dir / "summary.json").string(), r.mode, r.source.description, r.wall_s, ms.root_voxels,
      ms.planes, ms.points, vb ? boundary_score_json(*vb) : "", gb ? boundary_score_json(*gb) : "");
  if (r.source.simulated() && !r.source.conditions().empty()) {
    write_conditions((dir / "conditions.csv").string(), r.source.conditions());
  }
}

const std::optional<BoundaryScore>& ModeRun::visual_boundaries() const {
  return impl_->visual_boundaries;
}

const std::optional<BoundaryScore>& ModeRun::geometric_boundaries() const {
  return impl_->geometric_boundaries;
}

FigureRun ModeRun::figure_run() const {
  const Impl& r = *impl_;
  return r.recorder.figure_run(r.mode, r.source.description, r.config.policy.o_v_threshold);
}

void ModeRun::write_figures(const fs::path& dir) const {
#ifdef FIRE_LIVWO_HAVE_FIGURES
  FigureRun run = figure_run();
  if (impl_->geometric_boundaries) run.truth_degenerate = impl_->geometric_boundaries->truth;
  if (impl_->visual_boundaries) run.truth_smoke = impl_->visual_boundaries->truth;
  for (const std::string& note :
       {write_trajectory_png((dir / "trajectory.png").string(), run).note,
        write_degeneracy_png((dir / "degeneracy.png").string(), run).note}) {
    if (!note.empty()) {
      std::fprintf(stderr, "warning: --mode %s figures: %s\n", impl_->mode.c_str(), note.c_str());
    }
  }
  std::printf("figures         %s/{trajectory.png, degeneracy.png}\n", dir.string().c_str());
#else
  (void)dir;
  std::fprintf(stderr, "warning: built without OpenCV: no figures\n");
#endif
}

void ModeRun::print(const fs::path& dir) const {
  const Impl& r = *impl_;
  r.recorder.print(r.mode, r.source.description, dir.string(), r.source.simulated(), r.wall_s);
  r.pipeline->print_channels(r.mode, r.source);
  if (r.visual_boundaries) {
    std::printf("D_V vs truth    %s\n", boundary_score_line(*r.visual_boundaries).c_str());
  }
  if (r.geometric_boundaries) {
    std::printf("D_G vs truth    %s\n", boundary_score_line(*r.geometric_boundaries).c_str());
  }
}

}  // namespace fire_livwo::app
