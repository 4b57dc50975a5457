// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Map files of map_files.hpp: PGM by hand, PNG through libpng's simplified API, the map_server
/// YAML by a small strict parser (its format is flat: a dozen scalar keys), SHA-256 by OpenSSL.
#include "map/map_files.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <openssl/evp.h>
#include <png.h>

namespace vpf::sim::map {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& msg) {
  throw MapError(file + ": " + msg);
}

void check_size(const std::string& file, std::int64_t w, std::int64_t h) {
  if (w <= 0 || h <= 0) {
    fail(file, "image size " + std::to_string(w) + " x " + std::to_string(h) + " is empty");
  }
  if (w > kMaxSide || h > kMaxSide ||
      static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > kMaxCells) {
    fail(file, "image size " + std::to_string(w) + " x " + std::to_string(h) +
                   " is too large (at most " + std::to_string(kMaxSide) + " per side and " +
                   std::to_string(kMaxCells) + " cells)");
  }
}

// ---- PGM ----

class PgmHeader {
 public:
  PgmHeader(const std::string& b, const std::string& file) : b_(b), file_(file) {}

  std::int64_t next_int(const char* what) {
    // whitespace and # comments
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n') {
          ++pos_;
        }
      } else if (std::isspace(static_cast<unsigned char>(c)) != 0) {
        ++pos_;
      } else {
        break;
      }
    }
    std::int64_t v = 0;
    const char* first = b_.data() + pos_;
    const auto [ptr, ec] = std::from_chars(first, b_.data() + b_.size(), v);
    if (ec != std::errc() || ptr == first) {
      fail(file_, std::string("not a valid PGM image (bad ") + what + " in the header)");
    }
    pos_ += static_cast<std::size_t>(ptr - first);
    return v;
  }

  std::size_t& pos() { return pos_; }

 private:
  const std::string& b_;
  const std::string& file_;
  std::size_t pos_ = 2;
};

GrayImage decode_pgm(const std::string& b, const std::string& file) {
  const bool binary = b[1] == '5';
  PgmHeader h(b, file);
  const std::int64_t w = h.next_int("width");
  const std::int64_t ht = h.next_int("height");
  const std::int64_t maxval = h.next_int("maxval");
  check_size(file, w, ht);
  if (maxval < 1 || maxval > 65535) {
    fail(file, "not a valid PGM image (maxval " + std::to_string(maxval) + " not in 1..65535)");
  }
  GrayImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(ht);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(ht);
  img.pixels.resize(n);
  const auto scale = [&](std::int64_t v) {
    return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
  };
  if (binary) {
    std::size_t p = h.pos() + 1;  // exactly one whitespace byte after maxval
    const std::size_t bytes = maxval < 256 ? 1 : 2;
    if (b.size() < p || b.size() - p != n * bytes) {
      fail(file, "wrong size: the header says " + std::to_string(w) + " x " + std::to_string(ht) +
                     " pixels (" + std::to_string(n * bytes) + " bytes) but the file holds " +
                     std::to_string(b.size() < p ? 0 : b.size() - p) + " bytes of pixels");
    }
    for (std::size_t k = 0; k < n; ++k) {
      std::int64_t v = static_cast<unsigned char>(b[p]);
      if (bytes == 2) {
        v = v * 256 + static_cast<unsigned char>(b[p + 1]);
      }
      p += bytes;
      if (v > maxval) {
        fail(file, "not a valid PGM image (a sample exceeds maxval)");
      }
      img.pixels[k] = scale(v);
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      const std::int64_t v = h.next_int("sample");
      if (v < 0 || v > maxval) {
        fail(file, "not a valid PGM image (a sample exceeds maxval)");
      }
      img.pixels[k] = scale(v);
    }
  }
  return img;
}

// ---- PNG ----

GrayImage decode_png(const std::string& b, const std::string& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&png, b.data(), b.size()) == 0) {
    fail(file, std::string("not a valid PNG image (") + png.message + ")");
  }

  struct Free {
    png_image* p;

    ~Free() { png_image_free(p); }
  } guard{&png};

  check_size(file, png.width, png.height);
  const bool has_alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  png.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, rgba.data(), 0, nullptr) == 0) {
    fail(file, std::string("not a valid PNG image (") + png.message + ")");
  }
  GrayImage img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  img.pixels.resize(n);
  if (has_alpha) {
    img.alpha.resize(n);
  }
  for (std::size_t k = 0; k < n; ++k) {
    // map_server: the mean of the colour channels
    const unsigned sum = 0u + rgba[4 * k] + rgba[4 * k + 1] + rgba[4 * k + 2];
    img.pixels[k] = static_cast<std::uint8_t>((sum + 1) / 3);
    if (has_alpha) {
      img.alpha[k] = rgba[4 * k + 3];
    }
  }
  return img;
}

// ---- YAML ----

std::string trim(const std::string& s) {
  std::size_t a = 0, e = s.size();
  while (a < e && std::isspace(static_cast<unsigned char>(s[a])) != 0) {
    ++a;
  }
  while (e > a && std::isspace(static_cast<unsigned char>(s[e - 1])) != 0) {
    --e;
  }
  return s.substr(a, e - a);
}

// cuts a comment that starts a token (" #" or a leading "#"), outside quotes
std::string strip_comment(const std::string& s) {
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote != 0) {
      if (c == quote) {
        quote = 0;
      }
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(s[i - 1])) != 0)) {
      return s.substr(0, i);
    }
  }
  return s;
}

class YamlLine {
 public:
  YamlLine(std::string file, int line, std::string key, std::string value)
      : file_(std::move(file)), line_(line), key_(std::move(key)), value_(std::move(value)) {}

  [[noreturn]] void fail(const std::string& msg) const {
    throw MapError(file_ + ":" + std::to_string(line_) + ": " + key_ + ": " + msg);
  }

  double number() const { return number_of(value_); }

  const std::string& text() const { return value_; }

  double number_of(const std::string& text) const {
    double v = 0;
    const std::string t = trim(text);
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
      fail("expected a number, got '" + t + "'");
    }
    if (!std::isfinite(v)) {
      fail("must be a finite number, got '" + t + "'");
    }
    return v;
  }

  std::string string() const {
    const std::string& v = value_;
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) {
      return v.substr(1, v.size() - 2);
    }
    if (v.empty()) {
      fail("expected a string, got nothing");
    }
    return v;
  }

  std::vector<double> numbers() const {
    if (value_.size() < 2 || value_.front() != '[' || value_.back() != ']') {
      fail("expected a list [x, y, yaw], got '" + value_ + "'");
    }
    std::vector<double> out;
    std::stringstream ss(value_.substr(1, value_.size() - 2));
    std::string item;
    while (std::getline(ss, item, ',')) {
      out.push_back(number_of(item));
    }
    return out;
  }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string value_;
};

}  // namespace

std::string read_bytes(const std::string& file, std::uint64_t max_bytes) {
  // a regular file of bounded size only (never /dev/zero or a pipe)
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    fail(file, "cannot read the file (missing or not a regular file)");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec || size > max_bytes) {
    fail(file, "file too large (" + std::to_string(size) + " bytes; at most " +
                   std::to_string(max_bytes) + ")");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    fail(file, "cannot read the file (missing or not readable)");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (in.bad()) {
    fail(file, "cannot read the file");
  }
  if (s.size() > max_bytes) {
    fail(file, "file too large (" + std::to_string(s.size()) + " bytes; at most " +
                   std::to_string(max_bytes) + ")");
  }
  return s;
}

std::string sha256_hex(const std::string& bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr) != 1) {
    throw MapError("SHA-256 failed (OpenSSL)");
  }
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out += kHex[md[i] >> 4];
    out += kHex[md[i] & 15];
  }
  return out;
}

GrayImage decode_image(const std::string& bytes, const std::string& file) {
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    return decode_pgm(bytes, file);
  }
  static const char kPngSig[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() >= 8 && bytes.compare(0, 8, kPngSig, 8) == 0) {
    return decode_png(bytes, file);
  }
  fail(file, "not an image (expected a PGM (P5 or P2) or PNG file)");
}

MapYaml parse_map_yaml(const std::string& text, const std::string& file) {
  MapYaml y;
  std::set<std::string> seen;
  std::stringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') {
      raw.pop_back();
    }
    const std::string s = trim(strip_comment(raw));
    if (s.empty() || s == "---") {
      continue;
    }
    const std::size_t colon = s.find(':');
    if (colon == std::string::npos || colon == 0) {
      throw MapError(file + ":" + std::to_string(line) + ": expected 'key: value', got '" + s +
                     "'");
    }
    const std::string key = trim(s.substr(0, colon));
    const YamlLine v(file, line, key, trim(s.substr(colon + 1)));
    if (!seen.insert(key).second) {
      v.fail("repeated key");
    }
    if (key == "image") {
      y.image = v.string();
      y.has_image = true;
    } else if (key == "resolution") {
      y.resolution = v.number();
      if (!(*y.resolution >= kMinResolution && *y.resolution <= 100)) {
        v.fail("must be in [0.006, 100] m per cell (above Box2D's 5 mm slop), got " + v.text());
      }
    } else if (key == "origin") {
      y.origin = v.numbers();
      if (y.origin->size() != 3) {
        v.fail("expected [x, y, yaw], got a list of " + std::to_string(y.origin->size()));
      }
    } else if (key == "negate") {
      const double n = v.number();
      if (n != 0 && n != 1) {
        v.fail("must be 0 or 1");
      }
      y.negate = static_cast<int>(n);
    } else if (key == "occupied_thresh") {
      y.occupied_thresh = v.number();
      if (!(y.occupied_thresh >= 0 && y.occupied_thresh <= 1)) {
        v.fail("must be in [0, 1], got " + v.text());
      }
      y.has_occupied = true;
    } else if (key == "free_thresh") {
      y.free_thresh = v.number();
      if (!(y.free_thresh >= 0 && y.free_thresh <= 1)) {
        v.fail("must be in [0, 1], got " + v.text());
      }
      y.has_free = true;
    } else if (key == "mode") {
      y.mode = v.string();
      if (y.mode != "trinary" && y.mode != "scale" && y.mode != "raw") {
        v.fail("unknown mode '" + y.mode + "' (expected trinary, scale or raw)");
      }
    } else {
      v.fail(
          "unknown key (map_server keys: image, resolution, origin, negate, occupied_thresh, "
          "free_thresh, mode)");
    }
  }
  if (!y.has_image) {
    throw MapError(file + ": image: missing (required key)");
  }
  if (!y.resolution) {
    throw MapError(file + ": resolution: missing (required key)");
  }
  if (!y.origin) {
    throw MapError(file + ": origin: missing (required key)");
  }
  if (!(y.free_thresh < y.occupied_thresh)) {
    throw MapError(file + ": free_thresh: must be below occupied_thresh");
  }
  return y;
}

}  // namespace vpf::sim::map
