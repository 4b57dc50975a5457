// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A small JSON value with a writer (stable key order, 2-space indent) and a strict reader
/// (depth-limited, no exponent-free surprises: numbers are kept as their text), enough for
/// manifest.json and the per-seed metadata that --resume and merge read back.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csv.hpp"

namespace vpfsim {

/// A JSON value. Objects keep insertion order (the writer's output is stable).
class Json {
 public:
  enum class Type : std::uint8_t { kNull, kBool, kNumber, kString, kArray, kObject };

  Json() = default;

  static Json null() { return Json(); }

  static Json boolean(bool b) {
    Json j;
    j.type_ = Type::kBool;
    j.bool_ = b;
    return j;
  }

  /// A number from a double (non-finite values become null: JSON cannot express them).
  static Json number(double x) {
    if (!(x == x) || x - x != 0) {
      return Json();
    }
    Json j;
    j.type_ = Type::kNumber;
    j.text_ = format_double(x);
    return j;
  }

  template <class Int>
  static Json integer(Int x) {
    Json j;
    j.type_ = Type::kNumber;
    j.text_ = format_int(x);
    return j;
  }

  static Json string(std::string s) {
    Json j;
    j.type_ = Type::kString;
    j.text_ = std::move(s);
    return j;
  }

  static Json array() {
    Json j;
    j.type_ = Type::kArray;
    return j;
  }

  static Json object() {
    Json j;
    j.type_ = Type::kObject;
    return j;
  }

  [[nodiscard]] Type type() const { return type_; }

  [[nodiscard]] bool is_object() const { return type_ == Type::kObject; }

  [[nodiscard]] bool is_array() const { return type_ == Type::kArray; }

  [[nodiscard]] bool is_string() const { return type_ == Type::kString; }

  [[nodiscard]] bool is_number() const { return type_ == Type::kNumber; }

  [[nodiscard]] bool is_bool() const { return type_ == Type::kBool; }

  /// Appends to an array.
  Json& push(Json v) {
    items_.emplace_back(std::string(), std::move(v));
    return *this;
  }

  /// Sets a key of an object (replaces an existing one).
  Json& set(const std::string& key, Json v) {
    for (auto& kv : items_) {
      if (kv.first == key) {
        kv.second = std::move(v);
        return *this;
      }
    }
    items_.emplace_back(key, std::move(v));
    return *this;
  }

  /// Member of an object, or nullptr.
  [[nodiscard]] const Json* get(std::string_view key) const {
    if (type_ != Type::kObject) {
      return nullptr;
    }
    for (const auto& kv : items_) {
      if (kv.first == key) {
        return &kv.second;
      }
    }
    return nullptr;
  }

  [[nodiscard]] std::optional<std::string> get_string(std::string_view key) const {
    const Json* j = get(key);
    if (j == nullptr || !j->is_string()) {
      return std::nullopt;
    }
    return j->text_;
  }

  [[nodiscard]] std::optional<bool> get_bool(std::string_view key) const {
    const Json* j = get(key);
    if (j == nullptr || !j->is_bool()) {
      return std::nullopt;
    }
    return j->bool_;
  }

  [[nodiscard]] std::optional<double> get_number(std::string_view key) const {
    const Json* j = get(key);
    if (j == nullptr || !j->is_number()) {
      return std::nullopt;
    }
    return parse_double(j->text_);
  }

  [[nodiscard]] const std::string& text() const { return text_; }  ///< string or number text

  [[nodiscard]] bool as_bool() const { return bool_; }

  [[nodiscard]] std::size_t size() const { return items_.size(); }

  [[nodiscard]] const Json& at(std::size_t i) const { return items_[i].second; }

  [[nodiscard]] const std::string& key_at(std::size_t i) const { return items_[i].first; }

  /// Pretty text (2-space indent, trailing newline at top level).
  [[nodiscard]] std::string dump() const {
    std::string out;
    dump_to(out, 0);
    out += '\n';
    return out;
  }

  /// Appends this value as dump() writes it nested `indent` spaces deep (no trailing newline),
  /// so that a writer can stream a long array element by element instead of building it.
  void dump_nested(std::string& out, int indent) const { dump_to(out, indent); }

  /// Parses `text`; nullopt on any syntax error, trailing garbage or nesting deeper than 64.
  /// A member of the top-level object named `skip` is checked like the rest but left out: the
  /// readers of manifest.json's head (--resume, merge) then do not build its per-seed entries,
  /// a tree of about a kilobyte per seed.
  static std::optional<Json> parse(std::string_view text, std::string_view skip = {}) {
    std::size_t pos = 0;
    Json j;
    if (!parse_value(text, pos, j, 0, skip, true)) {
      return std::nullopt;
    }
    skip_ws(text, pos);
    if (pos != text.size()) {
      return std::nullopt;
    }
    return j;
  }

 private:
  static void escape(std::string& out, const std::string& s) {
    out += '"';
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        default:
          if (c < 0x20) {
            static const char* hex = "0123456789abcdef";
            out += "\\u00";
            out += hex[c >> 4];
            out += hex[c & 15];
          } else {
            out += ch;
          }
      }
    }
    out += '"';
  }

  void dump_to(std::string& out, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    switch (type_) {
      case Type::kNull:
        out += "null";
        return;
      case Type::kBool:
        out += bool_ ? "true" : "false";
        return;
      case Type::kNumber:
        out += text_;
        return;
      case Type::kString:
        escape(out, text_);
        return;
      case Type::kArray: {
        // arrays of scalars stay on one line (seed lists)
        bool scalars = true;
        for (const auto& kv : items_) {
          scalars = scalars && !kv.second.is_array() && !kv.second.is_object();
        }
        if (items_.empty()) {
          out += "[]";
          return;
        }
        if (scalars) {
          out += '[';
          for (std::size_t i = 0; i < items_.size(); ++i) {
            out += i == 0 ? "" : ", ";
            items_[i].second.dump_to(out, indent);
          }
          out += ']';
          return;
        }
        out += "[\n";
        for (std::size_t i = 0; i < items_.size(); ++i) {
          out += pad;
          items_[i].second.dump_to(out, indent + 2);
          out += i + 1 < items_.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "]";
        return;
      }
      case Type::kObject: {
        if (items_.empty()) {
          out += "{}";
          return;
        }
        out += "{\n";
        for (std::size_t i = 0; i < items_.size(); ++i) {
          out += pad;
          escape(out, items_[i].first);
          out += ": ";
          items_[i].second.dump_to(out, indent + 2);
          out += i + 1 < items_.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
        return;
      }
    }
  }

  static void skip_ws(std::string_view t, std::size_t& p) {
    while (p < t.size() && (t[p] == ' ' || t[p] == '\n' || t[p] == '\r' || t[p] == '\t')) {
      ++p;
    }
  }

  static bool parse_string(std::string_view t, std::size_t& p, std::string& out) {
    if (p >= t.size() || t[p] != '"') {
      return false;
    }
    ++p;
    while (p < t.size()) {
      const char c = t[p++];
      if (c == '"') {
        return true;
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        return false;
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (p >= t.size()) {
        return false;
      }
      const char e = t[p++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'u': {
          if (p + 4 > t.size()) {
            return false;
          }
          unsigned cp = 0;
          for (int k = 0; k < 4; ++k) {
            const char h = t[p++];
            cp <<= 4;
            if (h >= '0' && h <= '9') {
              cp |= static_cast<unsigned>(h - '0');
            } else if (h >= 'a' && h <= 'f') {
              cp |= static_cast<unsigned>(h - 'a' + 10);
            } else if (h >= 'A' && h <= 'F') {
              cp |= static_cast<unsigned>(h - 'A' + 10);
            } else {
              return false;
            }
          }
          // UTF-8 of a BMP code point (surrogates are kept as they are; we never write them)
          if (cp < 0x80) {
            out += static_cast<char>(cp);
          } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          }
          break;
        }
        default:
          return false;
      }
    }
    return false;
  }

  /// `keep` false: only checks the syntax (the value and its children are not stored).
  static bool parse_value(std::string_view t, std::size_t& p, Json& out, int depth,
                          std::string_view skip, bool keep) {
    if (depth > 64) {
      return false;
    }
    skip_ws(t, p);
    if (p >= t.size()) {
      return false;
    }
    const char c = t[p];
    if (c == '{') {
      out = object();
      ++p;
      skip_ws(t, p);
      if (p < t.size() && t[p] == '}') {
        ++p;
        return true;
      }
      while (true) {
        skip_ws(t, p);
        std::string key;
        if (!parse_string(t, p, key)) {
          return false;
        }
        skip_ws(t, p);
        if (p >= t.size() || t[p] != ':') {
          return false;
        }
        ++p;
        const bool keep_member = keep && (depth > 0 || skip.empty() || key != skip);
        Json v;
        if (!parse_value(t, p, v, depth + 1, {}, keep_member)) {
          return false;
        }
        if (keep_member) {
          out.items_.emplace_back(std::move(key), std::move(v));
        }
        skip_ws(t, p);
        if (p < t.size() && t[p] == ',') {
          ++p;
          continue;
        }
        if (p < t.size() && t[p] == '}') {
          ++p;
          return true;
        }
        return false;
      }
    }
    if (c == '[') {
      out = array();
      ++p;
      skip_ws(t, p);
      if (p < t.size() && t[p] == ']') {
        ++p;
        return true;
      }
      while (true) {
        Json v;
        if (!parse_value(t, p, v, depth + 1, {}, keep)) {
          return false;
        }
        if (keep) {
          out.items_.emplace_back(std::string(), std::move(v));
        }
        skip_ws(t, p);
        if (p < t.size() && t[p] == ',') {
          ++p;
          continue;
        }
        if (p < t.size() && t[p] == ']') {
          ++p;
          return true;
        }
        return false;
      }
    }
    if (c == '"') {
      out = Json::string("");
      return parse_string(t, p, out.text_);
    }
    if (t.substr(p, 4) == "true") {
      p += 4;
      out = boolean(true);
      return true;
    }
    if (t.substr(p, 5) == "false") {
      p += 5;
      out = boolean(false);
      return true;
    }
    if (t.substr(p, 4) == "null") {
      p += 4;
      out = Json();
      return true;
    }
    // number: validate with from_chars and keep the text
    std::size_t q = p;
    while (q < t.size() &&
           (std::string_view("+-0123456789.eE").find(t[q]) != std::string_view::npos)) {
      ++q;
    }
    if (q == p || !parse_double(t.substr(p, q - p))) {
      return false;
    }
    out = Json();
    out.type_ = Type::kNumber;
    out.text_ = std::string(t.substr(p, q - p));
    p = q;
    return true;
  }

  Type type_ = Type::kNull;
  bool bool_ = false;
  std::string text_;
  std::vector<std::pair<std::string, Json>> items_;
};

}  // namespace vpfsim
