// Overview picture of a scenario (OpenCV drawing, kept out of the public headers).
#include <fire_livwo/sim/overview.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fire_livwo/sim/camera_model.hpp>

namespace fire_livwo {

void write_overview_png(const std::string& path, const Simulator& sim) {
  const Scenario& sc = sim.scenario();
  const Trajectory& traj = sim.trajectory();
  const CentreLine& line = traj.centre_line();
  const double L = line.length();
  const double hw = 0.5 * sc.width_m;

  // Bounds of the tunnel in the top view.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (double s = 0.0; s <= L; s += 0.5) {
    const CentreLinePoint c = line.at(s);
    for (double k : {-1.0, 1.0}) {
      const Eigen::Vector3d p = c.c + k * (hw + 1.0) * c.left();
      xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    }
  }
  const int W = 1600;
  const int margin = 40;
  const double scale = (W - 2.0 * margin) / std::max(1.0, xmax - xmin);
  const int map_h = std::clamp(static_cast<int>((ymax - ymin) * scale) + 2 * margin + 60, 260, 900);
  auto px = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>(margin + (p.x() - xmin) * scale),
                     static_cast<int>(map_h - margin - (p.y() - ymin) * scale));
  };

  // Camera strip: a clear frame, each smoke peak, and the last section.
  std::vector<std::pair<std::string, double>> shots;
  double clear_s = std::min(3.0, 0.5 * L);
  for (const auto& z : sc.smoke) {
    if (z.start_m < clear_s + 1.0) clear_s = std::max(0.0, z.end_m + 3.0);
  }
  shots.emplace_back("clear s=" + std::to_string(static_cast<int>(clear_s)) + " m",
                     std::min(clear_s, L));
  for (const auto& z : sc.smoke) {
    shots.emplace_back(
        "smoke entry s=" +
            std::to_string(static_cast<int>(z.start_m + 0.3 * (z.peak_m - z.start_m))) + " m",
        z.start_m + 0.3 * (z.peak_m - z.start_m));
    shots.emplace_back("densest smoke s=" + std::to_string(static_cast<int>(z.peak_m)) + " m",
                       z.peak_m);
  }
  shots.emplace_back(sc.sections.back().name + " s=" +
                         std::to_string(static_cast<int>(L - 10.0 > 0 ? L - 10.0 : L * 0.9)) + " m",
                     L - 10.0 > 0 ? L - 10.0 : 0.9 * L);
  Scenario quiet = sc;
  CameraSimulator cam(quiet, sim.world(), sim.smoke(), line);
  const int thumb_h = 200;
  std::vector<cv::Mat> thumbs;
  for (const auto& [label, s] : shots) {
    CameraTruth truth;
    const Image img = cam.render(traj.at(traj.time_at_s(std::clamp(s, 0.0, L))), &truth);
    cv::Mat grey(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.data.data()));
    cv::Mat colour, resized;
    cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
    const int thumb_w = thumb_h * img.width / img.height;
    cv::resize(colour, resized, cv::Size(thumb_w, thumb_h), 0, 0, cv::INTER_NEAREST);
    char buf[96];
    std::snprintf(buf, sizeof(buf), "mean t=%.2f", truth.mean_transmittance);
    cv::putText(resized, label, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 255, 255}, 1);
    cv::putText(resized, buf, {6, thumb_h - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 255, 255}, 1);
    thumbs.push_back(resized);
  }
  int strip_w = 0;
  for (const auto& t : thumbs) strip_w += t.cols + 8;
  const int H = map_h + thumb_h + 40;
  cv::Mat canvas(H, std::max(W, strip_w + 16), CV_8UC3, cv::Scalar(30, 30, 30));

  // Tunnel outline filled by feature density (clutter within ±5 m), smoke as red overlay.
  for (double s = 0.0; s < L; s += 0.5) {
    const CentreLinePoint a = line.at(s), b = line.at(std::min(s + 0.5, L));
    const cv::Point quad[4] = {px(a.c + hw * a.left()), px(b.c + hw * b.left()),
                               px(b.c - hw * b.left()), px(a.c - hw * a.left())};
    const int richness = sim.world().clutter_near(s, 5.0);
    const double g = std::min(1.0, richness / 12.0);
    cv::Scalar colour(60 + 120 * g, 60 + 150 * g, 60);  // BGR: teal-green = rich
    const double beta = sim.smoke().beta(s);
    if (beta > 0.0) {
      const double k = std::min(1.0, beta / 1.0);
      colour = cv::Scalar(colour[0] * (1 - k), colour[1] * (1 - k), colour[2] * (1 - k) + 220 * k);
    }
    cv::fillConvexPoly(canvas, quad, 4, colour);
  }
  for (double k : {-1.0, 1.0}) {
    std::vector<cv::Point> wall;
    for (double s = 0.0; s <= L; s += 0.5) {
      const CentreLinePoint c = line.at(s);
      wall.push_back(px(c.c + k * hw * c.left()));
    }
    cv::polylines(canvas, wall, false, {200, 200, 200}, 1);
  }
  std::vector<cv::Point> route;
  for (double t = 0.0; t <= traj.duration(); t += 1.0) route.push_back(px(traj.at(t).p_G_I));
  cv::polylines(canvas, route, false, {255, 255, 255}, 1);
  for (const auto& cp : sim.control_points()) {
    cv::circle(canvas, px(cp.p_G), 5, {0, 215, 255}, 2);
    cv::putText(canvas, std::to_string(cp.id), px(cp.p_G) + cv::Point(-6, -10),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 215, 255}, 1);
  }
  for (std::size_t i = 0; i < sc.sections.size(); ++i) {
    const double s = line.section_start(static_cast<int>(i));
    const CentreLinePoint c = line.at(s);
    cv::line(canvas, px(c.c + hw * c.left()), px(c.c - hw * c.left()), {255, 255, 255}, 1);
    cv::putText(canvas, sc.sections[i].name, px(c.c - (hw + 2.5) * c.left()),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1);
  }
  char title[256];
  std::snprintf(title, sizeof(title),
                "scenario '%s': %.0f m, %.0f s | green = clutter density, red = smoke beta, "
                "white = trajectory, yellow = control points",
                sc.name.c_str(), L, traj.duration());
  cv::putText(canvas, title, {margin, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {255, 255, 255}, 1);
  int x = 8;
  for (const auto& t : thumbs) {
    t.copyTo(canvas(cv::Rect(x, map_h + 20, t.cols, t.rows)));
    x += t.cols + 8;
  }
  if (!cv::imwrite(path, canvas)) throw std::runtime_error("cannot write overview '" + path + "'");
}

}  // namespace fire_livwo
