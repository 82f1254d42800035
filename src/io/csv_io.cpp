// Control-point and condition CSV files (see csv_io.hpp).
#include <fire_livwo/io/csv_io.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "text_util.hpp"

namespace fire_livwo {
namespace {

using namespace io_detail;

/// Reads the data lines of a CSV file after checking its header against the accepted ones; calls
/// `row(fields, line_no, line)` for each (as many fields as the header that matched).
template <typename RowFn>
void read_csv(const std::string& path, const char* what, const std::vector<std::string>& headers,
              RowFn row) {
  const std::string& header = headers.front();  // the current one, named in errors
  std::size_t columns = 0;
  std::ifstream in = open_in(path, what);
  std::string line;
  std::size_t line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const auto fields = split(text, ',', false);
    if (!have_header) {
      std::string got;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i) got += ',';
        got += std::string(trim(fields[i]));
      }
      for (const std::string& h : headers) {
        if (got == h) columns = split(h, ',', false).size();
      }
      if (columns == 0) {
        throw std::runtime_error(
            line_error(path, line_no, line, "expected the header '" + header + "'"));
      }
      have_header = true;
      continue;
    }
    if (fields.size() != columns) {
      throw std::runtime_error(line_error(path, line_no, line,
                                          "expected " + std::to_string(columns) +
                                              " comma-separated fields, found " +
                                              std::to_string(fields.size())));
    }
    row(fields, line_no, line);
  }
  if (in.bad()) throw std::runtime_error(std::string("reading ") + what + " '" + path + "' failed");
  if (!have_header) {
    throw std::runtime_error(std::string(what) + " '" + path + "': no header line '" + header +
                             "'");
  }
}

/// Field i as a number; `finite` rejects nan/inf.
double number_field(const std::vector<std::string_view>& f, std::size_t i, const char* name,
                    bool finite, const std::string& path, std::size_t line_no,
                    const std::string& line) {
  double v = 0.0;
  if (!parse_double(f[i], v) || (finite && !std::isfinite(v))) {
    throw std::runtime_error(line_error(path, line_no, line,
                                        std::string("column '") + name + "' ('" +
                                            std::string(trim(f[i])) + "') is not a " +
                                            (finite ? "finite " : "") + "number"));
  }
  return v;
}

int int_field(const std::vector<std::string_view>& f, std::size_t i, const char* name,
              const std::string& path, std::size_t line_no, const std::string& line) {
  long long v = 0;
  if (!parse_int(f[i], v) || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max()) {
    throw std::runtime_error(line_error(path, line_no, line,
                                        std::string("column '") + name + "' ('" +
                                            std::string(trim(f[i])) + "') is not an integer"));
  }
  return static_cast<int>(v);
}

void check_time_order(double t, double prev_t, bool have_prev, const std::string& path,
                      std::size_t line_no, const std::string& line) {
  if (have_prev && t < prev_t) {
    throw std::runtime_error(line_error(path, line_no, line,
                                        "time " + format_double(t) + " is before the previous " +
                                            format_double(prev_t) +
                                            " (rows must be in time order)"));
  }
}

}  // namespace

std::vector<ControlPointRef> read_control_points(const std::string& path, std::vector<double>* s) {
  std::vector<ControlPointRef> out;
  if (s) s->clear();
  read_csv(
      path, "control points file", {kControlPointsCsvHeader},
      [&](const std::vector<std::string_view>& f, std::size_t line_no, const std::string& line) {
        ControlPointRef c;
        c.id = int_field(f, 0, "id", path, line_no, line);
        c.t = number_field(f, 1, "t", true, path, line_no, line);
        const double sv = number_field(f, 2, "s", false, path, line_no, line);
        c.p_G.x() = number_field(f, 3, "x", true, path, line_no, line);
        c.p_G.y() = number_field(f, 4, "y", true, path, line_no, line);
        c.p_G.z() = number_field(f, 5, "z", true, path, line_no, line);
        check_time_order(c.t, out.empty() ? 0.0 : out.back().t, !out.empty(), path, line_no, line);
        out.push_back(c);
        if (s) s->push_back(sv);
      });
  return out;
}

void write_control_points(const std::string& path, const std::vector<ControlPointRef>& points,
                          const std::vector<double>& s) {
  if (!s.empty() && s.size() != points.size()) {
    throw std::invalid_argument("write_control_points '" + path + "': " + std::to_string(s.size()) +
                                " path positions for " + std::to_string(points.size()) + " points");
  }
  std::ofstream out = open_out(path, "control points file");
  out << kControlPointsCsvHeader << '\n';
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ControlPointRef& c = points[i];
    out << c.id << ',' << format_double(c.t) << ','
        << format_double(s.empty() ? std::numeric_limits<double>::quiet_NaN() : s[i]) << ','
        << format_double(c.p_G.x()) << ',' << format_double(c.p_G.y()) << ','
        << format_double(c.p_G.z()) << '\n';
  }
  close_out(out, path);
}

void write_conditions(const std::string& path, const std::vector<ConditionSample>& conditions) {
  std::ofstream out = open_out(path, "conditions file");
  out << kConditionsCsvHeader << '\n';
  for (const ConditionSample& c : conditions) {
    out << format_double(c.t) << ',' << format_double(c.s) << ',' << c.section << ','
        << format_double(c.beta_per_m) << ',' << format_double(c.camera_mean_transmittance) << ','
        << c.clutter_10m << ',' << c.lidar_wall_returns << ',' << c.lidar_smoke_returns << ','
        << format_double(c.wheel_slip) << ',' << format_double(c.ideal_s_p) << ','
        << format_double(c.ideal_s_r) << '\n';
  }
  close_out(out, path);
}

std::vector<ConditionSample> read_conditions(const std::string& path) {
  std::vector<ConditionSample> out;
  read_csv(
      path, "conditions file", {kConditionsCsvHeader, kConditionsCsvHeaderV1},
      [&](const std::vector<std::string_view>& f, std::size_t line_no, const std::string& line) {
        ConditionSample c;
        c.t = number_field(f, 0, "t", true, path, line_no, line);
        c.s = number_field(f, 1, "s", true, path, line_no, line);
        c.section = int_field(f, 2, "section", path, line_no, line);
        c.beta_per_m = number_field(f, 3, "beta_per_m", true, path, line_no, line);
        c.camera_mean_transmittance =
            number_field(f, 4, "camera_mean_transmittance", true, path, line_no, line);
        c.clutter_10m = int_field(f, 5, "clutter_10m", path, line_no, line);
        c.lidar_wall_returns = int_field(f, 6, "lidar_wall_returns", path, line_no, line);
        c.lidar_smoke_returns = int_field(f, 7, "lidar_smoke_returns", path, line_no, line);
        c.wheel_slip = number_field(f, 8, "wheel_slip", true, path, line_no, line);
        if (f.size() > 9) {  // NaN (not computed) is allowed; +inf is a fully free block
          c.ideal_s_p = number_field(f, 9, "ideal_s_p", false, path, line_no, line);
          c.ideal_s_r = number_field(f, 10, "ideal_s_r", false, path, line_no, line);
        }
        check_time_order(c.t, out.empty() ? 0.0 : out.back().t, !out.empty(), path, line_no, line);
        out.push_back(c);
      });
  return out;
}

}  // namespace fire_livwo
