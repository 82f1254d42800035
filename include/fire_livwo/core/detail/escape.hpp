#pragma once
/// @file Untrusted bytes (a field name, a topic, a header line of a file from somebody else)
/// made safe to quote in an error message: shared by every module that reports them.

#include <cstddef>
#include <string>
#include <string_view>

namespace fire_livwo {
namespace detail {

/// `bytes` with printable ASCII kept and everything else (control characters, bytes ≥ 0x7f,
/// quote and backslash) escaped as \xNN, \', \\; cut after `max_bytes` input bytes with
/// "...(N bytes)" appended. The result is quoted by the caller: "field '" + escape_bytes(f) + "'".
inline std::string escape_bytes(std::string_view bytes, std::size_t max_bytes = 80) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  const std::size_t n = bytes.size() < max_bytes ? bytes.size() : max_bytes;
  out.reserve(n + 8);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == '\\' || c == '\'') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (n < bytes.size()) out += "...(" + std::to_string(bytes.size()) + " bytes)";
  return out;
}

}  // namespace detail
}  // namespace fire_livwo
