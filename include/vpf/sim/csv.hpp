// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The one CSV reader and writer of the simulator and vpfsim (issue #18): locale-free numbers
/// with std::to_chars (the shortest form that reads back to the same double; `nan`, `inf`,
/// `-inf` for non-finite values), fields quoted RFC 4180 style only when they contain a comma,
/// a quote, CR or LF, and a strict line splitter. Header-only; no file I/O.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace vpf::sim::csv {

/// Shortest round-trip text of `x` (locale-independent).
inline std::string format_double(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// Decimal text of an integer.
template <class Int>
std::string format_int(Int x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// The decimal text of `ticks` x `period`, computed in integers from the period's shortest
/// decimal text, so that 234 ticks of 0.1 s print as `23.4` (the product in double arithmetic
/// is 23.400000000000002). Falls back to format_double(ticks * period) when ticks < 0, the
/// period is not finite and positive, or the product does not fit 64 bits.
inline std::string format_ticks(long long ticks, double period) {
  if (ticks < 0 || !(period > 0) || !(period < 1e300)) {
    return format_double(static_cast<double>(ticks) * period);
  }
  // the period as m x 10^exponent, from its shortest text ("0.1", "2.5e-07")
  const std::string p = format_double(period);
  const std::size_t e_at = p.find('e');
  const std::string mantissa = p.substr(0, e_at);
  int exponent = e_at == std::string::npos ? 0 : std::stoi(p.substr(e_at + 1));
  std::uint64_t m = 0;
  for (const char c : mantissa) {
    if (c != '.') {
      m = m * 10 + static_cast<std::uint64_t>(c - '0');
    }
  }
  if (const std::size_t dot = mantissa.find('.'); dot != std::string::npos) {
    exponent -= static_cast<int>(mantissa.size() - dot - 1);
  }
  const auto t = static_cast<std::uint64_t>(ticks);
  if (m != 0 && t > UINT64_MAX / m) {
    return format_double(static_cast<double>(ticks) * period);
  }
  // digits x 10^exponent, written out in fixed notation without trailing zeros
  std::string digits = format_int(t * m);
  if (digits == "0") {
    return digits;
  }
  if (exponent >= 0) {
    return digits + std::string(static_cast<std::size_t>(exponent), '0');
  }
  const auto frac = static_cast<std::size_t>(-exponent);
  if (digits.size() <= frac) {
    digits.insert(0, frac - digits.size() + 1, '0');
  }
  digits.insert(digits.size() - frac, ".");
  while (digits.back() == '0') {
    digits.pop_back();
  }
  if (digits.back() == '.') {
    digits.pop_back();
  }
  return digits;
}

/// Parses a whole field as a number of type T with std::from_chars (a double in any form
/// format_double writes, or a decimal integer: an optional '-' for signed types, no '+', no
/// spaces); nullopt when it is empty, not a number, out of range or followed by anything.
template <class T>
std::optional<T> parse_number(std::string_view s) {
  if (s.empty()) {
    return std::nullopt;
  }
  T x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    return std::nullopt;
  }
  return x;
}

/// Parses a whole field as a double (as written by format_double); nullopt otherwise.
inline std::optional<double> parse_double(std::string_view s) {
  return parse_number<double>(s);
}

/// Parses a whole field as an unsigned 64-bit decimal integer; nullopt otherwise.
inline std::optional<std::uint64_t> parse_u64(std::string_view s) {
  return parse_number<std::uint64_t>(s);
}

/// Parses a whole field as a signed int; nullopt otherwise.
inline std::optional<int> parse_int(std::string_view s) {
  return parse_number<int>(s);
}

/// `x` [s], a time or a duration the run counts in whole control ticks of `period` (when a
/// robot stopped, how long it waited or stood still), written as its tick count's decimal
/// text: 229 ticks of 0.1 s print as 22.9 where the product prints as 22.900000000000002. A
/// value that is not within 1e-9 (relative) of a whole number of ticks prints as itself.
inline std::string format_tick_multiple(double x, double period) {
  if (!(period > 0) || !std::isfinite(x) || !std::isfinite(period)) {
    return format_double(x);
  }
  const double n = std::round(x / period);
  if (!(n >= 0 && n <= 9e15) || std::fabs(n * period - x) > 1e-9 * std::max(1.0, std::fabs(x))) {
    return format_double(x);
  }
  return format_ticks(static_cast<long long>(n), period);
}

/// One CSV field, quoted when needed.
inline std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) {
    return std::string(s);
  }
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') {
      out += '"';
    }
    out += c;
  }
  out += '"';
  return out;
}

/// Builds one CSV line (without the trailing newline).
class CsvRow {
 public:
  CsvRow& str(std::string_view s) {
    sep();
    line_ += csv_field(s);
    return *this;
  }

  CsvRow& num(double x) {
    sep();
    line_ += format_double(x);
    return *this;
  }

  template <class Int>
  CsvRow& integer(Int x) {
    sep();
    line_ += format_int(x);
    return *this;
  }

  /// An empty field (a value that does not exist, e.g. the metrics of a crashed seed).
  CsvRow& empty() {
    sep();
    return *this;
  }

  [[nodiscard]] const std::string& line() const { return line_; }

 private:
  void sep() {
    if (!first_) {
      line_ += ',';
    }
    first_ = false;
  }

  std::string line_;
  bool first_ = true;
};

/// Splits one CSV line (no newline) into fields; nullopt on an unterminated quote or garbage
/// after a closing quote.
inline std::optional<std::vector<std::string>> split_csv_line(std::string_view line) {
  std::vector<std::string> fields;
  std::string cur;
  std::size_t i = 0;
  while (true) {
    cur.clear();
    if (i < line.size() && line[i] == '"') {
      // quoted field
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cur += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        cur += line[i++];
      }
      if (!closed || (i < line.size() && line[i] != ',')) {
        return std::nullopt;
      }
    } else {
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') {
          return std::nullopt;
        }
        cur += line[i++];
      }
    }
    fields.push_back(cur);
    if (i >= line.size()) {
      break;
    }
    ++i;  // the comma
  }
  return fields;
}

/// Splits text into lines at '\n' (a final newline does not start an empty line). Lines that
/// were terminated are marked so a reader can tell a truncated last line.
inline std::vector<std::string_view> split_lines(std::string_view text, bool* last_terminated) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) {
      lines.push_back(text.substr(start));
      if (last_terminated != nullptr) {
        *last_terminated = false;
      }
      return lines;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  if (last_terminated != nullptr) {
    *last_terminated = true;
  }
  return lines;
}

}  // namespace vpf::sim::csv
