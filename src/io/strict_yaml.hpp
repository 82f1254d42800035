#pragma once
// The strict YAML reader of fire_livwo's configuration files (calibration.yaml, scenarios):
// every key must be read once (an unknown key is an error, with a hint when only its unit
// suffix differs from an expected key), values are typed and range-checked, and every error
// throws std::invalid_argument as "<source>: key '<key path>' = '<value>': <why>".
// Private and header-only (yaml-cpp stays out of the installed headers); used by the io and
// sim modules, which both link yaml-cpp.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "text_util.hpp"

namespace fire_livwo::io_detail {

/// The values a number may take: [lo, hi], or (lo, hi] when `open_lo`. Default: any finite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();  ///< lower bound
  double hi = std::numeric_limits<double>::infinity();   ///< upper bound (inclusive)
  bool open_lo = false;                                  ///< true: lo itself is refused
};

/// Numbers >= lo.
inline Range at_least(double lo) { return Range{lo, std::numeric_limits<double>::infinity()}; }
/// Numbers > lo.
inline Range above(double lo) { return Range{lo, std::numeric_limits<double>::infinity(), true}; }

/// Strips a unit suffix (`_m`, `_deg`, ...) so that `speed` and `speed_mps` share a stem.
inline std::string key_stem(const std::string& key) {
  static const char* const kSuffixes[] = {
      "_mps3_rthz", "_mps2_rthz", "_radps2_rthz", "_radps_rthz", "_per_100m", "_per_m",
      "_radps",     "_mps2",      "_mps",         "_deg",        "_rad",      "_hz",
      "_ms",        "_m",         "_s",           "_px",         "_pct",      "_dn"};
  for (const char* suf : kSuffixes) {
    const std::string s(suf);
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) {
      return key.substr(0, key.size() - s.size());
    }
  }
  return key;
}

/// A node as it reads in the file (flow style for lists and maps).
inline std::string yaml_text(const YAML::Node& n) {
  if (!n.IsDefined()) return "<missing>";
  if (n.IsNull()) return "<null>";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

/// Throws the error of a configuration value. @throws std::invalid_argument, always.
[[noreturn]] inline void yaml_fail(const std::string& source, const std::string& key_path,
                                   const std::string& value, const std::string& why) {
  throw std::invalid_argument(source + ": key '" + key_path + "' = '" + value + "': " + why);
}

/// A YAML map with its key path; records which keys were read so that finish() can reject the
/// others. Getters without `_or` need the key; those with `_or` return the fallback when it is
/// absent (or null).
class YamlMap {
 public:
  /// @param path the map's key path ("" for the root); @param source the file, for messages
  YamlMap(YAML::Node node, std::string path, std::string source)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
    if (!node_.IsMap()) fail(path_.empty() ? "<root>" : path_, yaml_text(node_), "expected a map");
  }

  /// @throws std::invalid_argument naming the source, `key_path`, `value` and why.
  [[noreturn]] void fail(const std::string& key_path, const std::string& value,
                         const std::string& why) const {
    yaml_fail(source_, key_path, value, why);
  }
  /// The full path of a key of this map ("lidar.rate_hz").
  [[nodiscard]] std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  /// The file or name given for messages.
  [[nodiscard]] const std::string& source() const { return source_; }

  /// The node of a key, or an undefined node when absent (the key counts as known).
  YAML::Node optional(const std::string& key) {
    known_.insert(key);
    return node_[key];
  }
  /// The node of a required key. @throws std::invalid_argument when it is absent or null,
  /// naming the key, or a key of the same quantity under another unit.
  YAML::Node required(const std::string& key) {
    YAML::Node n = optional(key);
    if (present(n)) return n;
    for (const auto& kv : node_) {  // the same quantity under another unit?
      const std::string other = kv.first.as<std::string>();
      if (other != key && key_stem(other) == key_stem(key)) {
        fail(key_path(other), yaml_text(kv.second),
             "wrong or missing unit, expected '" + key + "'");
      }
    }
    fail(key_path(key), "<missing>", "required key is missing");
  }

  /// A required number within `range`.
  double number(const std::string& key, Range range = {}) {
    return checked_number(required(key), key, range);
  }
  /// An optional number within `range`.
  double number_or(const std::string& key, double fallback, Range range = {}) {
    const YAML::Node n = optional(key);
    return present(n) ? checked_number(n, key, range) : fallback;
  }
  /// A required integer in [lo, hi].
  int integer(const std::string& key, int lo, int hi) {
    return checked_integer(required(key), key, lo, hi);
  }
  /// An optional integer in [lo, hi].
  int integer_or(const std::string& key, int fallback, int lo, int hi) {
    const YAML::Node n = optional(key);
    return present(n) ? checked_integer(n, key, lo, hi) : fallback;
  }
  /// A required non-negative 64-bit integer.
  std::uint64_t unsigned_integer(const std::string& key) {
    const YAML::Node n = required(key);
    std::uint64_t v = 0;
    if (!n.IsScalar() || !YAML::convert<std::uint64_t>::decode(n, v)) {
      fail(key_path(key), yaml_text(n), "must be a non-negative integer");
    }
    return v;
  }
  /// An optional true / false.
  bool boolean_or(const std::string& key, bool fallback) {
    const YAML::Node n = optional(key);
    if (!present(n)) return fallback;
    bool b = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
      fail(key_path(key), yaml_text(n), "must be true or false");
    }
    return b;
  }
  /// A required string.
  std::string text(const std::string& key) { return checked_text(required(key), key); }
  /// An optional string.
  std::string text_or(const std::string& key, const std::string& fallback) {
    const YAML::Node n = optional(key);
    return present(n) ? checked_text(n, key) : fallback;
  }
  /// A required string that names one of `options`; returns its value.
  template <typename T>
  T choice(const std::string& key, std::initializer_list<std::pair<const char*, T>> options) {
    const std::string t = text(key);
    std::string names;
    for (const auto& o : options) {
      if (t == o.first) return o.second;
      names += (names.empty() ? "" : ", ") + std::string(o.first);
    }
    fail(key_path(key), t, "must be one of " + names);
  }
  /// A required list of 3 numbers, each within ±bound.
  Eigen::Vector3d vec3(const std::string& key,
                       double bound = std::numeric_limits<double>::infinity()) {
    return checked_vec3(required(key), key, bound);
  }
  /// An optional list of 3 numbers, each within ±bound.
  Eigen::Vector3d vec3_or(const std::string& key, const Eigen::Vector3d& fallback, double bound) {
    const YAML::Node n = optional(key);
    return present(n) ? checked_vec3(n, key, bound) : fallback;
  }
  /// A required rows × cols matrix written as a list of rows.
  Eigen::MatrixXd matrix(const std::string& key, int rows, int cols) {
    const YAML::Node n = required(key);
    const std::string what = "must be a list of " + std::to_string(rows) + " rows of " +
                             std::to_string(cols) + " numbers";
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(rows)) {
      fail(key_path(key), yaml_text(n), what);
    }
    Eigen::MatrixXd M(rows, cols);
    for (int r = 0; r < rows; ++r) {
      const YAML::Node row = n[static_cast<std::size_t>(r)];
      if (!row.IsSequence() || row.size() != static_cast<std::size_t>(cols)) {
        fail(key_path(key), yaml_text(n), what);
      }
      for (int c = 0; c < cols; ++c) M(r, c) = finite(row[static_cast<std::size_t>(c)], key);
    }
    return M;
  }
  /// A required sub-map.
  YamlMap child(const std::string& key) { return YamlMap(required(key), key_path(key), source_); }
  /// An optional sub-map (empty when absent: its getters give their fallbacks).
  YamlMap child_or_empty(const std::string& key) {
    YAML::Node n = optional(key);
    if (!present(n)) n = YAML::Node(YAML::NodeType::Map);
    return YamlMap(n, key_path(key), source_);
  }
  /// A list of maps, each with the path "key[i]"; required: a non-empty list; optional: absent
  /// gives an empty list.
  std::vector<YamlMap> maps(const std::string& key, bool required_non_empty) {
    const YAML::Node n = required_non_empty ? required(key) : optional(key);
    std::vector<YamlMap> out;
    if (!present(n)) return out;
    if (!n.IsSequence() || (required_non_empty && n.size() == 0)) {
      fail(key_path(key), yaml_text(n),
           required_non_empty ? "must be a non-empty list" : "must be a list");
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      out.emplace_back(n[i], key_path(key) + "[" + std::to_string(i) + "]", source_);
    }
    return out;
  }

  /// Rejects the keys that were never asked for; hints at the expected unit suffix.
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (known_.count(key)) continue;
      std::string hint;
      for (const auto& k : known_) {
        if (key_stem(k) == key_stem(key)) hint = " (wrong or missing unit? expected '" + k + "')";
      }
      fail(key_path(key), yaml_text(kv.second), "unknown key" + hint);
    }
  }

 private:
  static bool present(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

  double finite(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    if (!n.IsScalar() || !parse_double(n.Scalar(), v) || !std::isfinite(v)) {
      fail(key_path(key), yaml_text(n), "must be a finite number");
    }
    return v;
  }
  double checked_number(const YAML::Node& n, const std::string& key, Range r) const {
    const double v = finite(n, key);
    if (!(r.open_lo ? v > r.lo : v >= r.lo) || !(v <= r.hi)) {
      const std::string lo = format_double(r.lo);
      fail(key_path(key), yaml_text(n),
           std::isinf(r.hi) ? std::string("must be ") + (r.open_lo ? "> " : ">= ") + lo
                            : std::string("must be in ") + (r.open_lo ? "(" : "[") + lo + ", " +
                                  format_double(r.hi) + "]");
    }
    return v;
  }
  int checked_integer(const YAML::Node& n, const std::string& key, int lo, int hi) const {
    const double v = finite(n, key);
    if (std::floor(v) != v || v < lo || v > hi) {
      fail(key_path(key), yaml_text(n),
           "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(v);
  }
  std::string checked_text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key_path(key), yaml_text(n), "must be a string");
    return n.Scalar();
  }
  Eigen::Vector3d checked_vec3(const YAML::Node& n, const std::string& key, double bound) const {
    if (!n.IsSequence() || n.size() != 3) {
      fail(key_path(key), yaml_text(n), "must be a list of 3 numbers");
    }
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      v[i] = finite(n[static_cast<std::size_t>(i)], key);
      if (std::abs(v[i]) > bound) {
        fail(key_path(key), yaml_text(n), "components must be within ±" + format_double(bound));
      }
    }
    return v;
  }

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::set<std::string> known_;
};

}  // namespace fire_livwo::io_detail
