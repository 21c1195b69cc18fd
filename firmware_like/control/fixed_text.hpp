// Text into a caller's fixed buffer, for the control thread: failsafe reasons, the status topic,
// the timing table. It never allocates and never throws (std::to_chars, no locale, no printf),
// and it truncates instead of overflowing; the buffer always stays NUL-terminated.
#pragma once

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace bcnav::fw::control {

class FixedText {
 public:
  explicit FixedText(std::span<char> buffer) : buf_(buffer) {
    if (!buf_.empty()) buf_[0] = '\0';
  }

  FixedText& str(std::string_view s) {
    for (const char c : s) put(c);
    return *this;
  }
  FixedText& ch(char c, std::size_t n = 1) {
    for (std::size_t i = 0; i < n; ++i) put(c);
    return *this;
  }
  FixedText& num(std::uint64_t v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    return str(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  FixedText& num(std::int64_t v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    return str(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  // Fixed-point with `decimals` digits; NaN and Inf come out as "nan" / "inf".
  FixedText& fixed(double v, int decimals) {
    char tmp[48];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::fixed, decimals);
    if (r.ec != std::errc()) return str("?");
    return str(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  // Right-aligned in a column of `width` characters (for tables).
  FixedText& fixed_right(double v, int decimals, std::size_t width) {
    char tmp[48];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::fixed, decimals);
    const std::string_view s =
        r.ec == std::errc() ? std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)) : "?";
    if (s.size() < width) ch(' ', width - s.size());
    return str(s);
  }
  FixedText& num_right(std::uint64_t v, std::size_t width) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    const auto n = static_cast<std::size_t>(r.ptr - tmp);
    if (n < width) ch(' ', width - n);
    return str(std::string_view(tmp, n));
  }
  FixedText& str_left(std::string_view s, std::size_t width) {
    str(s);
    if (s.size() < width) ch(' ', width - s.size());
    return *this;
  }

  std::size_t size() const { return len_; }
  bool truncated() const { return truncated_; }
  const char* c_str() const { return buf_.empty() ? "" : buf_.data(); }

 private:
  void put(char c) {
    if (len_ + 1 >= buf_.size()) {  // keep room for the terminator
      truncated_ = true;
      return;
    }
    buf_[len_++] = c;
    buf_[len_] = '\0';
  }

  std::span<char> buf_;
  std::size_t len_ = 0;
  bool truncated_ = false;
};

}  // namespace bcnav::fw::control
