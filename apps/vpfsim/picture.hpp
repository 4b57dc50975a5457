// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The picture files of `render` and `field`: the format follows the --out name (.svg, .png,
/// and .html for an animation), an unknown extension is refused before anything is drawn or
/// written, and PNG is the SVG rasterised by rsvg-convert (Debian's librsvg2-bin, which
/// scripts/setup.sh installs).

#include <cerrno>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "fsutil.hpp"
#include "seeds.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;  // NOLINT: POSIX, for posix_spawnp

namespace vpfsim {

enum class PictureFormat { kSvg, kPng, kHtml };

/// The format `out` asks for; throws UsageError for any other extension (`animation`: the
/// formats of `render --animate`, SVG with SMIL or self-contained HTML; PNG is a still).
inline PictureFormat picture_format(const std::string& out, bool animation) {
  const std::string ext = fs::path(out).extension().string();
  if (ext == ".svg") {
    return PictureFormat::kSvg;
  }
  if (ext == ".png" && !animation) {
    return PictureFormat::kPng;
  }
  if (ext == ".html" && animation) {
    return PictureFormat::kHtml;
  }
  const std::string allowed = animation ? ".svg (SMIL) or .html" : ".svg or .png";
  throw UsageError("--out " + out + ": " +
                   (ext.empty() ? std::string("no extension") : "unknown extension '" + ext + "'") +
                   " (" + (animation ? "--animate writes " : "writes ") + allowed +
                   "); nothing was written");
}

/// `svg` rasterised to PNG bytes by `rsvg-convert` at `zoom` (run without a shell; the SVG
/// goes through a temporary file). Throws IoError when the tool is missing or fails.
inline std::string svg_to_png(const std::string& svg, double zoom = 1.0) {
  std::string tmpl = (fs::temp_directory_path() / "vpfsim_svg_XXXXXX").string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) {
    throw IoError("cannot create a temporary file for rsvg-convert: " + errno_text(errno));
  }

  struct Remove {
    std::string path;

    ~Remove() { ::unlink(path.c_str()); }
  } remove{tmpl};

  write_all(fd, svg, tmpl);
  ::close(fd);
  int out[2];
  if (::pipe(out) != 0) {
    throw IoError("pipe: " + errno_text(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  posix_spawn_file_actions_addclose(&actions, out[1]);
  const std::string z = std::to_string(zoom);
  std::vector<std::string> args = {"rsvg-convert", "-f", "png", "-z", z, tmpl};
  std::vector<char*> argv;
  for (auto& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, "rsvg-convert", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  if (rc != 0) {
    ::close(out[0]);
    throw IoError("cannot run rsvg-convert (" + errno_text(rc) +
                  "): PNG needs it; install Debian's librsvg2-bin (scripts/setup.sh does), or "
                  "write .svg");
  }
  std::string png;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      break;
    }
    png.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || png.compare(0, 4, "\x89PNG") != 0) {
    throw IoError("rsvg-convert failed to rasterise the picture (exit status " +
                  std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st)) + ")");
  }
  return png;
}

/// Writes the picture `svg` (or, for kHtml, the document as it is) to `out` atomically, in
/// the format picture_format() chose.
inline void write_picture(const std::string& out, const std::string& doc, PictureFormat f) {
  atomic_write(out, f == PictureFormat::kPng ? svg_to_png(doc) : doc);
}

}  // namespace vpfsim
