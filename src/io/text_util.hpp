#pragma once
// Private helpers of the io module: exact, locale-independent number formatting and parsing
// (std::to_chars / std::from_chars: the shortest text that reads back to the same double).

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fire_livwo/core/detail/escape.hpp>

namespace fire_livwo::io_detail {

/// Shortest round-trip text of a double ("nan", "inf", "-inf" for the non-finite values).
inline std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

inline std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Parses the whole of `s` (surrounding blanks allowed, a leading '+' allowed) as a double.
inline bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

/// Parses the whole of `s` as a decimal integer.
inline bool parse_int(std::string_view s, long long& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

/// Splits on a single-character separator; `skip_empty` merges runs (whitespace columns).
inline std::vector<std::string_view> split(std::string_view s, char sep, bool skip_empty) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep || (skip_empty && sep == ' ' && s[i] == '\t')) {
      std::string_view field = s.substr(start, i - start);
      if (!skip_empty || !field.empty()) out.push_back(field);
      start = i + 1;
    }
  }
  return out;
}

/// "path:line N: 'text': why", the shape of every parse error of the io module.
inline std::string line_error(const std::string& path, std::size_t line_no, std::string_view text,
                              const std::string& why) {
  return path + ":" + std::to_string(line_no) + ": '" + detail::escape_bytes(trim(text), 200) +
         "': " + why;
}

/// Opens a file for reading. @throws std::runtime_error naming the path.
inline std::ifstream open_in(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(std::string(what) + " '" + path + "' cannot be opened for reading");
  return in;
}

/// Opens a file for writing (truncating). @throws std::runtime_error naming the path.
inline std::ofstream open_out(const std::string& path, const char* what) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw std::runtime_error(std::string(what) + " '" + path + "' cannot be opened for writing");
  return out;
}

/// Flushes and closes; @throws std::runtime_error naming the path when a write failed.
inline void close_out(std::ofstream& out, const std::string& path) {
  out.flush();
  out.close();
  if (!out) throw std::runtime_error("writing '" + path + "' failed");
}

}  // namespace fire_livwo::io_detail
