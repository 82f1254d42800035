// OpenCV calibration files through cv::FileStorage; see opencv_calibration.hpp.
#include <fire_livwo/vision/opencv_calibration.hpp>

#include <opencv2/core.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fire_livwo {
namespace {

[[noreturn]] void bad(const std::string& path, const std::string& key, const std::string& what) {
  throw std::invalid_argument("camera calibration " + path + ": key '" + key + "' " + what);
}

int read_size(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode n = fs[key];
  if (n.empty()) bad(path, key, "is missing");
  if (!n.isInt()) bad(path, key, "must be an integer");
  const int v = static_cast<int>(n);
  if (v <= 0) bad(path, key, "must be > 0, got " + std::to_string(v));
  return v;
}

// Entries of a matrix node (an !!opencv-matrix or a plain map with rows, cols, data).
std::vector<double> read_matrix(const cv::FileStorage& fs, const std::string& path,
                                const std::string& key, int* rows, int* cols) {
  const cv::FileNode n = fs[key];
  if (n.empty()) bad(path, key, "is missing");
  if (!n.isMap()) bad(path, key, "must be a matrix (a map with rows, cols and data)");
  const cv::FileNode r = n["rows"], c = n["cols"], d = n["data"];
  if (r.empty() || c.empty() || d.empty()) bad(path, key, "needs rows, cols and data");
  if (!r.isInt() || !c.isInt()) bad(path, key, "rows and cols must be integers");
  *rows = static_cast<int>(r);
  *cols = static_cast<int>(c);
  if (!d.isSeq()) bad(path, key, "data must be a sequence");
  std::vector<double> v;
  for (const cv::FileNode& e : d) {
    if (!e.isReal() && !e.isInt()) bad(path, key, "data must hold numbers");
    const double x = static_cast<double>(e);
    if (!std::isfinite(x)) bad(path, key, "holds a non-finite value");
    v.push_back(x);
  }
  if (*rows < 0 || *cols < 0 ||
      v.size() != static_cast<std::size_t>(*rows) * static_cast<std::size_t>(*cols)) {
    bad(path, key,
        "has " + std::to_string(v.size()) + " values for " + std::to_string(*rows) + "x" +
            std::to_string(*cols));
  }
  return v;
}

}  // namespace

CameraIntrinsics load_opencv_camera_intrinsics(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("camera calibration " + path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  // OpenCV's YAML parser wants the "%YAML:1.0" header that ROS camera_calibration omits.
  const bool is_xml = yaml.find("<?xml") != std::string::npos;
  if (!is_xml && yaml.rfind("%YAML", 0) != 0) yaml = "%YAML:1.0\n" + yaml;
  cv::FileStorage fs;
  try {
    fs.open(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY |
                      (is_xml ? cv::FileStorage::FORMAT_XML : cv::FileStorage::FORMAT_YAML));
  } catch (const cv::Exception& e) {
    throw std::runtime_error("camera calibration " + path + ": cannot parse the file (" + e.msg +
                             ")");
  }
  if (!fs.isOpened()) throw std::runtime_error("camera calibration " + path + ": cannot parse");
  CameraIntrinsics K;
  K.width = read_size(fs, path, "image_width");
  K.height = read_size(fs, path, "image_height");

  int rows = 0, cols = 0;
  const std::vector<double> m = read_matrix(fs, path, "camera_matrix", &rows, &cols);
  if (rows != 3 || cols != 3) {
    bad(path, "camera_matrix",
        "must be 3x3, got " + std::to_string(rows) + "x" + std::to_string(cols));
  }
  K.fx = m[0];
  K.cx = m[2];
  K.fy = m[4];
  K.cy = m[5];
  if (!(K.fx > 0.0) || !(K.fy > 0.0)) bad(path, "camera_matrix", "needs fx > 0 and fy > 0");
  if (m[1] != 0.0) bad(path, "camera_matrix", "has a skew (entry (0,1)) this model does not have");
  if (m[3] != 0.0 || m[6] != 0.0 || m[7] != 0.0 || m[8] != 1.0) {
    bad(path, "camera_matrix", "must have the last row (0 0 1) and entry (1,0) = 0");
  }

  const std::vector<double> d = read_matrix(fs, path, "distortion_coefficients", &rows, &cols);
  if (!(rows == 1 || cols == 1) || (d.size() != 4 && d.size() != 5)) {
    bad(path, "distortion_coefficients",
        "must be a vector of 4 or 5 plumb-bob coefficients (k1 k2 p1 p2 [k3]), got " +
            std::to_string(rows) + "x" + std::to_string(cols));
  }
  if (d.size() == 5 && d[4] != 0.0) {
    bad(path, "distortion_coefficients",
        "has k3 = " + std::to_string(d[4]) + "; this camera model has k1 k2 p1 p2 only");
  }
  K.k1 = d[0];
  K.k2 = d[1];
  K.p1 = d[2];
  K.p2 = d[3];
  return K;
}

}  // namespace fire_livwo
