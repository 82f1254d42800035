// The simulator's stream (see simulator.hpp).
#include <fire_livwo/sim/simulator.hpp>

#include <fire_livwo/detect/geometric_degeneracy.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>
#include <variant>

#include <fire_livwo/sim/camera_model.hpp>
#include <fire_livwo/sim/imu_model.hpp>
#include <fire_livwo/sim/lidar_model.hpp>
#include <fire_livwo/sim/radar_model.hpp>
#include <fire_livwo/sim/wheel_model.hpp>

namespace fire_livwo {

namespace {
/// One thread that renders the camera's frames one at a time, on request.
class CameraWorker {
 public:
  using Result = std::pair<Image, double>;  // image, its mean transmittance
  CameraWorker(CameraSimulator& camera, const Trajectory& trajectory)
      : camera_(camera), trajectory_(trajectory), thread_([this] { loop(); }) {}
  ~CameraWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  CameraWorker(const CameraWorker&) = delete;
  CameraWorker& operator=(const CameraWorker&) = delete;

  /// Frame k at time t starts rendering (none may be pending).
  void start(long k, double t) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      k_ = k, t_ = t, requested_ = true, done_ = false;
    }
    cv_.notify_all();
  }
  /// The frame started and not yet taken (-1: none).
  long pending() const { return k_; }
  /// Waits for the pending frame and hands it over (rethrows what the render threw).
  Result take() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return done_; });
    done_ = false;
    k_ = -1;
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return std::move(result_);
  }
  /// Waits until no render runs.
  void wait_idle() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !requested_; });
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return quit_ || requested_; });
      if (quit_) return;
      const double t = t_;
      lock.unlock();
      Result r;
      std::exception_ptr error;
      try {
        r.first = camera_.render(trajectory_.at(t));
        r.second = camera_.last_mean_transmittance();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      result_ = std::move(r);
      error_ = error;
      requested_ = false;
      done_ = true;
      cv_.notify_all();
    }
  }

  CameraSimulator& camera_;
  const Trajectory& trajectory_;
  std::mutex mutex_;
  std::condition_variable cv_;
  long k_ = -1;  // pending frame (written by the simulator's thread only)
  double t_ = 0.0;
  bool requested_ = false, done_ = false, quit_ = false;
  Result result_;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts after the members above exist
};
}  // namespace

namespace {
/// Path window of the ideal geometric scores [m]: the information of every scan within ±1 m is
/// summed, so that the truth is the geometry of a place a few metres long, what the ±3 m rule
/// judges. Scan by scan, Tunnel1's s_p crosses the threshold for 0.2–2 m as pillars and niches
/// pass (26 true D_G intervals on the `mine`; 6 with this window).
constexpr double kIdealWindowM = 2.0;
}  // namespace

struct Simulator::Impl {
  Scenario scenario;
  SimulatorOptions options;
  Trajectory trajectory;
  World world;
  SmokeField smoke;
  ImuSimulator imu;
  LidarSimulator lidar;
  RadarSimulator radar;
  CameraSimulator camera;
  WheelSimulator wheel;
  std::array<double, 5> rate{};
  std::array<long, 5> index{};
  std::array<bool, 5> enabled{};
  std::vector<ConditionSample> conditions;
  // Per conditions row, its scan's ideal information; rows before `ideal_settled` have their
  // final (centred-window) ideal scores.
  std::vector<Eigen::Matrix<double, 6, 6>> ideal_information;
  std::size_t ideal_settled = 0;

  /// ConditionSample::ideal_s_p / ideal_s_r of row i from the information of the rows within
  /// ±kIdealWindowM / 2 of its path position (those recorded so far).
  void score_ideal(std::size_t i) {
    const double h = 0.5 * kIdealWindowM, s_i = conditions[i].s;
    Eigen::Matrix<double, 6, 6> H = ideal_information[i];
    for (std::size_t j = i; j-- > 0 && std::abs(conditions[j].s - s_i) <= h;) {
      H += ideal_information[j];
    }
    for (std::size_t j = i + 1; j < conditions.size() && std::abs(conditions[j].s - s_i) <= h;
         ++j) {
      H += ideal_information[j];
    }
    const GeometricDegeneracyResult g = GeometricDegeneracyDetector().evaluate(H);
    conditions[i].ideal_s_p = g.s_p();
    conditions[i].ideal_s_r = g.s_r();
  }
  /// Scores the newest row with the window so far, and settles every row whose window is
  /// complete (all: every row, at the end of the stream).
  void settle_ideal(bool all) {
    if (conditions.empty()) return;
    const double s_new = conditions.back().s;
    score_ideal(conditions.size() - 1);
    while (ideal_settled < conditions.size() &&
           (all || conditions[ideal_settled].s + 0.5 * kIdealWindowM < s_new)) {
      score_ideal(ideal_settled++);
    }
  }
  double last_mean_t = 1.0;
  double last_t = 0.0;
  // The next camera frame, rendered on a thread of its own (single-threaded) while this one
  // simulates the other sensors up to its stamp: the camera's state (auto-exposure, path hint)
  // depends only on its own earlier frames and each sensor draws from its own random stream, so
  // the stream's bytes do not change. Declared last: stopped before what it reads is destroyed.
  std::unique_ptr<CameraWorker> camera_ahead;

  explicit Impl(const Scenario& sc, SimulatorOptions opt)
      : scenario(sc),
        options(opt),
        trajectory(scenario),
        world(scenario),
        smoke(scenario.smoke),
        imu(scenario),
        lidar(scenario, world, smoke, trajectory.centre_line()),
        radar(scenario, world),
        camera(scenario, world, smoke, trajectory.centre_line()),
        wheel(scenario) {
    rate = {scenario.imu.rate_hz, scenario.lidar.rate_hz, scenario.radar.rate_hz,
            scenario.camera.rate_hz, scenario.wheel.rate_hz};
    enabled = {opt.imu, opt.lidar, opt.radar, opt.camera, opt.wheel};
    if (opt.start_time_s > 0.0) {
      for (std::size_t j = 0; j < 5; ++j) {
        index[j] = static_cast<long>(std::ceil(opt.start_time_s * rate[j] - 1e-9));
      }
      last_t = opt.start_time_s;
    }
  }

  /// Stamp of the k-th measurement of sensor j (no drift: k/rate).
  [[nodiscard]] double stamp(std::size_t j, long k) const {
    return static_cast<double>(k) / rate[j];
  }
  [[nodiscard]] bool in_range(std::size_t j, long k) const {
    const double end = stamp(j, k) + (j == 1 ? 1.0 / rate[j] : 0.0);  // a scan must finish
    return end <= end_time() + 1e-9;
  }
  [[nodiscard]] double end_time() const {
    return std::min(trajectory.duration(), options.max_duration_s);
  }
  /// Starts rendering the camera's next frame (index[3]) unless it is running or out of range.
  void start_camera_ahead() {
    if (!enabled[3] || !in_range(3, index[3])) return;
    if (!camera_ahead) {
      camera.set_threads(1);  // its tiles would compete with this thread and the consumers
      camera_ahead = std::make_unique<CameraWorker>(camera, trajectory);
    }
    if (camera_ahead->pending() >= 0) return;
    camera_ahead->start(index[3], stamp(3, index[3]));
  }
  /// The k-th camera frame: the one rendered ahead, or rendered now.
  std::pair<Image, double> camera_frame(long k, double t) {
    if (camera_ahead && camera_ahead->pending() == k) return camera_ahead->take();
    if (camera_ahead) camera_ahead->wait_idle();  // (never: frames are taken in order)
    Image img = camera.render(trajectory.at(t));
    return {std::move(img), camera.last_mean_transmittance()};
  }

  /// The fault sensor j is in at time t, if any (the first listed wins).
  [[nodiscard]] const SensorFault* fault_at(std::size_t j, double t) const {
    for (const SensorFault& f : scenario.faults) {
      if (static_cast<std::size_t>(f.sensor) == j && t >= f.start_s && t < f.end_s) return &f;
    }
    return nullptr;
  }
};

namespace {
// A blacked-out sensor keeps publishing, with nothing in its messages.
void black_out(Measurement& m) {
  if (auto* scan = std::get_if<LidarScan>(&m)) {
    scan->points.clear();
  } else if (auto* radar = std::get_if<RadarScan>(&m)) {
    radar->points.clear();
  } else if (auto* image = std::get_if<Image>(&m)) {
    std::fill(image->data.begin(), image->data.end(), std::uint8_t{0});
  } else if (auto* twist = std::get_if<WheelTwist>(&m)) {
    twist->v_W.setZero();
    if (twist->yaw_rate) twist->yaw_rate = 0.0;
  }
}
}  // namespace

Simulator::Simulator(const Scenario& scenario, SimulatorOptions options)
    : impl_(std::make_unique<Impl>(scenario, options)) {}
Simulator::~Simulator() = default;

bool Simulator::next(Measurement& m) {
  for (;;) {
    const int j = next_sensor(m);
    if (j < 0) return false;
    const SensorFault* f = impl_->fault_at(static_cast<std::size_t>(j), impl_->last_t);
    if (f == nullptr) return true;
    if (f->kind == FaultKind::kBlackout) {
      black_out(m);
      return true;
    }
    // kDropout: the message is never sent (the LiDAR's conditions row stays: the tunnel is there).
  }
}

int Simulator::next_sensor(Measurement& m) {
  Impl& s = *impl_;
  s.start_camera_ahead();  // the first frame (later ones start when the one before is taken)
  std::size_t best = 5;
  double best_t = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < 5; ++j) {
    if (!s.enabled[j] || !s.in_range(j, s.index[j])) continue;
    const double t = s.stamp(j, s.index[j]);
    if (t < best_t) best_t = t, best = j;
  }
  if (best == 5) {
    s.settle_ideal(true);  // the end of the stream: the last rows' windows are what there is
    return -1;
  }
  const long k = s.index[best]++;
  s.last_t = best_t;
  const Trajectory& traj = s.trajectory;
  switch (best) {
    case 0:
      m = s.imu.sample(traj.at(best_t));
      break;
    case 1: {
      LidarScanStats st;
      m = s.lidar.scan(
          best_t, [&traj](double t) { return traj.at(t); }, &st);
      ConditionSample c;
      c.t = best_t;
      const TrajectoryState x = traj.at(best_t);
      c.s = x.s;
      c.section = traj.centre_line().at(x.s).section;
      c.beta_per_m = s.smoke.beta(x.s);
      c.camera_mean_transmittance = s.last_mean_t;
      c.clutter_10m = s.world.clutter_near(x.s, 5.0);
      c.lidar_wall_returns = st.wall_returns;
      c.lidar_smoke_returns = st.smoke_returns;
      c.wheel_slip = s.wheel.slip_at(x.s);
      s.conditions.push_back(c);
      // The truth of the geometric detector: eq. (21) on the ideal information (no threshold).
      s.ideal_information.push_back(st.ideal_information);
      s.settle_ideal(false);
      break;
    }
    case 2:
      m = s.radar.scan(traj.at(best_t));
      break;
    case 3: {
      auto [image, mean_t] = s.camera_frame(k, best_t);
      m = std::move(image);
      s.last_mean_t = mean_t;
      s.start_camera_ahead();  // the next frame, while the other sensors catch up to it
      // A LiDAR scan stamped with this frame was emitted just before it (ties: LiDAR first):
      // its conditions row gets this frame's transmittance, not the previous frame's.
      if (!s.conditions.empty() && std::abs(s.conditions.back().t - best_t) < 1e-9) {
        s.conditions.back().camera_mean_transmittance = s.last_mean_t;
      }
      break;
    }
    default:
      m = s.wheel.measure(best_t, [&traj](double t) { return traj.at(t); });
      break;
  }
  return static_cast<int>(best);
}

double Simulator::duration() const { return impl_->trajectory.duration(); }
double Simulator::end_time() const { return impl_->end_time(); }
double Simulator::progress() const {
  const double t0 = std::max(0.0, impl_->options.start_time_s);
  return std::clamp((impl_->last_t - t0) / std::max(1e-9, impl_->end_time() - t0), 0.0, 1.0);
}
const Scenario& Simulator::scenario() const { return impl_->scenario; }
const World& Simulator::world() const { return impl_->world; }
const Trajectory& Simulator::trajectory() const { return impl_->trajectory; }
const SmokeField& Simulator::smoke() const { return impl_->smoke; }
const std::vector<ConditionSample>& Simulator::conditions() const { return impl_->conditions; }
std::size_t Simulator::camera_rays() const {
  if (impl_->camera_ahead) impl_->camera_ahead->wait_idle();  // its count is being written
  return impl_->camera.rays_cast();
}

std::vector<ControlPoint> Simulator::control_points() const {
  std::vector<ControlPoint> out;
  const Trajectory& traj = impl_->trajectory;
  const int n = impl_->scenario.control_points;
  const double end = impl_->end_time();
  // Over the part of the route the stream covers (the whole line for a full run).
  const double L = end >= traj.duration() ? traj.centre_line().length() : traj.at(end).s;
  for (int i = 0; i < n; ++i) {
    ControlPoint c;
    c.id = i;
    if (L > 1e-3) {
      c.s = L * i / (n - 1);
      c.t = i == 0 ? 0.0 : std::min(traj.time_at_s(c.s), end);
    } else {  // the stream ends before the robot moves
      c.t = end * i / (n - 1);
    }
    const TrajectoryState x = traj.at(c.t);
    c.s = x.s;
    c.p_G = x.p_G_I;
    out.push_back(c);
  }
  return out;
}

}  // namespace fire_livwo
