// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Byte screening and TOML parsing of parse.hpp.

#include "scenario/parse.hpp"

#include <cctype>
#include <cstdio>
#include <string>
#include <string_view>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf::sim::loader {

namespace {

/// Length of the UTF-8 sequence at text[i] when it is well formed (shortest form, no surrogate,
/// at most U+10FFFF), else 0.
std::size_t utf8_length(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) {
    return static_cast<unsigned char>(text[k]);
  };
  const unsigned char c = byte(i);
  std::size_t n = 0;
  unsigned cp = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1FU;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0FU;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07U;
  } else {
    return 0;
  }
  if (i + n > text.size()) {
    return 0;
  }
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0U) != 0x80U) {
      return 0;
    }
    cp = (cp << 6U) | (byte(i + k) & 0x3FU);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  if (overlong || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
    return 0;
  }
  return n;
}

/// One pass over a scenario's bytes that knows where comments and strings are, so that UTF-8
/// can be allowed there and nowhere else (keys, bare values and the syntax stay ASCII).
class Screen {
 public:
  Screen(const std::string& file, const std::string& text) : file_(file), text_(text) {}

  void run() {
    std::size_t i = 0;
    int depth = 0;           // [ ] and { } nesting inside a value
    bool in_value = false;   // after the '=' of a key/value line until the value ends
    bool line_start = true;  // nothing but blanks yet on this line
    bool in_header = false;  // inside a [table] or [[array]] header
    while (i < text_.size()) {
      const auto c = static_cast<unsigned char>(text_[i]);
      if (c == '\n') {
        in_value = in_value && depth > 0;  // a multi-line array goes on
        in_header = false;
        line_start = true;
        ++i;
        continue;
      }
      if (c == '#') {
        i = comment(i);
        continue;
      }
      if (c == '"' || c == '\'') {
        i = string(i, in_header);
        line_start = false;
        continue;
      }
      plain(i);
      if (c == '[') {
        in_header = in_header || (!in_value && line_start);
        depth += in_value ? 1 : 0;
      } else if (c == '{') {
        depth += in_value ? 1 : 0;
      } else if ((c == ']' || c == '}') && in_value && depth > 0) {
        --depth;
      } else if (c == '=' && !in_value && !in_header) {
        in_value = true;
      }
      line_start = line_start && (c == ' ' || c == '\t' || c == '\r');
      ++i;
    }
  }

 private:
  /// A byte outside comments and strings: printable ASCII, tab, or the CR of a CRLF.
  void plain(std::size_t i) const {
    const auto c = static_cast<unsigned char>(text_[i]);
    if (c >= 0x80) {
      fail(i,
           "is not ASCII (keys and everything outside comments and strings are ASCII; "
           "UTF-8 text is allowed in comments and string values)");
    }
    control(i);
  }

  /// Refuses a control character other than tab, LF and the CR of a CRLF.
  void control(std::size_t i) const {
    const auto c = static_cast<unsigned char>(text_[i]);
    const bool ok = c == '\n' || c == '\t' || c >= 0x20 ||
                    (c == '\r' && i + 1 < text_.size() && text_[i + 1] == '\n');
    if (!ok || c == 0x7F) {
      fail(i, "is a control character (binary or corrupted file?)");
    }
  }

  /// One byte (or UTF-8 sequence) of a comment or string at i; returns the next position.
  std::size_t text_char(std::size_t i) const {
    if (static_cast<unsigned char>(text_[i]) < 0x80) {
      control(i);
      return i + 1;
    }
    const std::size_t n = utf8_length(text_, i);
    if (n == 0) {
      fail(i, "is not valid UTF-8");
    }
    return i + n;
  }

  std::size_t comment(std::size_t i) const {
    while (i < text_.size() && text_[i] != '\n') {
      i = text_char(i);
    }
    return i;
  }

  /// The string starting at i (any of the four kinds); returns the position after it. Its
  /// non-ASCII text is refused when it is a key: in a header, or followed by '=' or '.'.
  std::size_t string(std::size_t i, bool in_header) const {
    const char q = text_[i];
    const bool multi = text_.compare(i, 3, std::string(3, q)) == 0;
    std::size_t j = i + (multi ? 3 : 1);
    std::size_t first_non_ascii = std::string::npos;
    while (j < text_.size()) {
      const char c = text_[j];
      if (c == q) {
        std::size_t run = 0;
        while (j + run < text_.size() && text_[j + run] == q) {
          ++run;
        }
        if (!multi || run >= 3) {
          j += multi ? run : 1;  // up to two quotes may end a multi-line string's text
          break;
        }
        j += run;
        continue;
      }
      if (c == '\n' && !multi) {
        break;  // unterminated: the parser says so
      }
      if (c == '\\' && q == '"') {
        j = escape(j, multi);
        continue;
      }
      if (static_cast<unsigned char>(c) >= 0x80 && first_non_ascii == std::string::npos) {
        first_non_ascii = j;
      }
      j = text_char(j);
    }
    std::size_t k = j;
    while (k < text_.size() && (text_[k] == ' ' || text_[k] == '\t')) {
      ++k;
    }
    const bool key = in_header || (k < text_.size() && (text_[k] == '=' || text_[k] == '.'));
    if (key && first_non_ascii != std::string::npos) {
      fail(first_non_ascii,
           "is not ASCII (keys are ASCII, quoted ones too; UTF-8 text is allowed in comments "
           "and string values)");
    }
    return j;
  }

  /// The escape at j (a backslash) of a basic string; returns the position after it.
  /// toml++ 3.3 classifies the character after a backslash, and after a line-ending
  /// backslash's blanks, with a Unicode table that is undefined behaviour for most non-ASCII
  /// characters (dependencies.md §4.4): those are refused here.
  std::size_t escape(std::size_t j, bool multi) const {
    std::size_t k = j + 1;
    if (multi) {
      while (k < text_.size() &&
             (text_[k] == ' ' || text_[k] == '\t' || text_[k] == '\n' || text_[k] == '\r')) {
        control(k);
        ++k;
      }
    }
    if (k >= text_.size()) {
      return k;
    }
    if (static_cast<unsigned char>(text_[k]) >= 0x80) {
      fail(k,
           "is not ASCII and follows a backslash (escape it as \\uXXXX, or start the line "
           "after a line-ending backslash with an ASCII character)");
    }
    control(k);
    return k + 1;
  }

  /// "file:line:col: byte 0xC3 <why>"; the column counts characters (UTF-8 sequences).
  [[noreturn]] void fail(std::size_t at, const std::string& why) const {
    std::size_t line = 1;
    std::size_t col = 1;
    for (std::size_t i = 0; i < at; ++i) {
      const auto c = static_cast<unsigned char>(text_[i]);
      if (c == '\n') {
        ++line;
        col = 1;
      } else if ((c & 0xC0U) != 0x80U) {
        ++col;
      }
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text_[at]));
    throw ScenarioError(file_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": byte " +
                        hex + " " + why);
  }

  const std::string& file_;
  const std::string& text_;
};

}  // namespace

void screen_bytes(const std::string& file, const std::string& text) {
  if (text.empty()) {
    throw ScenarioError(file + ":1:1: empty scenario file");
  }
  Screen(file, text).run();
}

std::string key_near(const std::string& text, std::size_t line, std::size_t col) {
  std::string table;
  std::string key;
  std::size_t n = 1;
  std::size_t b = 0;
  while (b < text.size() && n <= line) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) {
      e = text.size();
    }
    std::string l = text.substr(b, e - b);
    if (n == line) {
      l = l.substr(0, col > 0 ? col - 1 : 0);  // only what precedes the error on its line
    }
    const std::size_t first = l.find_first_not_of(" \t");
    l = first == std::string::npos ? "" : l.substr(first);
    if (!l.empty() && l[0] == '[') {
      const std::size_t open = l.find_first_not_of('[');
      const std::size_t close = l.find(']');
      if (open != std::string::npos && close != std::string::npos && close > open) {
        table = l.substr(open, close - open);
        key.clear();
      }
    } else if (!l.empty() && (std::isalnum(static_cast<unsigned char>(l[0])) != 0 || l[0] == '_' ||
                              l[0] == '"')) {
      const std::size_t eq = l.find('=');
      if (eq != std::string::npos) {
        std::string k = l.substr(0, eq);
        while (!k.empty() && (k.back() == ' ' || k.back() == '\t')) {
          k.pop_back();
        }
        key = k;
      }
    }
    b = e + 1;
    ++n;
  }
  if (key.empty()) {
    return table;
  }
  return table.empty() ? key : table + "." + key;
}

toml::table parse_text(const std::string& text, const std::string& file) {
  try {
    return toml::parse(std::string_view(text), std::string_view(file));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    // "cannot redefine" points at the start of the offending key or header itself
    const bool redefine = e.description().find("redefine") != std::string_view::npos;
    const std::string near = key_near(text, b.line, redefine ? std::string::npos : b.column);
    throw ScenarioError(file + ":" + std::to_string(b.line == 0 ? 1 : b.line) + ":" +
                        std::to_string(b.column == 0 ? 1 : b.column) + ": " +
                        (near.empty() ? std::string() : near + ": ") +
                        "syntax error: " + std::string(e.description()));
  }
}

}  // namespace vpf::sim::loader
