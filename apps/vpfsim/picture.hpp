// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The picture files of `render` and `field`: the format follows the --out name (.svg, .png,
/// and .html, .mp4 or .gif for an animation), an unknown extension is refused before anything
/// is drawn or written, PNG is the SVG rasterised by rsvg-convert (Debian's librsvg2-bin) and a
/// video is rasterised frames joined by ffmpeg (Debian's ffmpeg); scripts/setup.sh installs
/// both.

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "fsutil.hpp"
#include "seeds.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;  // NOLINT: POSIX, for posix_spawnp

namespace vpfsim {

enum class PictureFormat { kSvg, kPng, kHtml, kMp4, kGif };

/// Whether `f` is a video that ffmpeg joins from rasterised frames.
inline bool is_video(PictureFormat f) {
  return f == PictureFormat::kMp4 || f == PictureFormat::kGif;
}

/// The format `out` asks for; throws UsageError for any other extension (`animation`: the
/// formats of `render --animate`, SVG with SMIL, self-contained HTML, or a video; PNG is a
/// still).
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
  if (ext == ".mp4" && animation) {
    return PictureFormat::kMp4;
  }
  if (ext == ".gif" && animation) {
    return PictureFormat::kGif;
  }
  const std::string allowed = animation ? ".svg (SMIL), .html, .mp4 or .gif"
                                        : ".svg or .png (.mp4 and .gif with --animate)";
  throw UsageError("--out " + out + ": " +
                   (ext.empty() ? std::string("no extension") : "unknown extension '" + ext + "'") +
                   " (" + (animation ? "--animate writes " : "writes ") + allowed +
                   "); nothing was written");
}

/// A directory of temporary files, removed with everything in it when it goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "vpfsim_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      throw IoError("cannot create a temporary directory: " + errno_text(errno));
    }
    path_ = tmpl;
  }

  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }

  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Runs `args` (args[0] looked up in PATH, no shell) with stdin from /dev/null and its stdout
/// and stderr into `log` (a file), and waits. Throws IoError naming `why` and the Debian
/// package `package` when the program cannot be started; returns its exit status (128 + the
/// signal when a signal ended it).
inline int run_tool(std::vector<std::string> args, const fs::path& log, const std::string& package,
                    const std::string& why) {
  pid_t pid = 0;
  const int rc = spawn_logged(args, log, true, pid);
  if (rc != 0) {
    throw IoError("cannot run " + args[0] + " (" + errno_text(rc) + "): " + why +
                  "; install Debian's " + package + " (scripts/setup.sh does)");
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/// The last lines of a tool's log, for an error message.
inline std::string log_tail(const fs::path& log) {
  std::string text = read_file(log).value_or("");
  while (!text.empty() && text.back() == '\n') {
    text.pop_back();
  }
  const std::size_t cut = text.size() > 600 ? text.rfind('\n', text.size() - 600) : 0;
  return text.substr(cut == std::string::npos ? 0 : cut);
}

/// Rasterises the SVG file `svg` to the PNG file `png` with rsvg-convert: `width_px` wide
/// (height in proportion), or at `zoom` when width_px is 0. Throws IoError when the tool is
/// missing or fails.
inline void rasterise(const fs::path& svg, const fs::path& png, double zoom, int width_px,
                      const fs::path& log) {
  std::vector<std::string> args = {"rsvg-convert", "-f", "png"};
  if (width_px > 0) {
    args.insert(args.end(), {"-w", std::to_string(width_px), "-a"});
  } else {
    args.insert(args.end(), {"-z", std::to_string(zoom)});
  }
  args.insert(args.end(), {"-o", png.string(), svg.string()});
  const int st = run_tool(args, log, "librsvg2-bin", "PNG and video need it; or write .svg");
  if (st != 0) {
    throw IoError("rsvg-convert failed to rasterise the picture (exit status " +
                  std::to_string(st) + "): " + log_tail(log));
  }
}

/// `svg` rasterised to PNG bytes by `rsvg-convert` at `zoom` (run without a shell, through
/// temporary files). Throws IoError when the tool is missing or fails.
inline std::string svg_to_png(const std::string& svg, double zoom = 1.0) {
  const TempDir tmp;
  atomic_write(tmp.path() / "picture.svg", svg);
  rasterise(tmp.path() / "picture.svg", tmp.path() / "picture.png", zoom, 0,
            tmp.path() / "rsvg.log");
  const auto png = read_file(tmp.path() / "picture.png");
  if (!png || png->compare(0, 4, "\x89PNG") != 0) {
    throw IoError("rsvg-convert wrote no PNG");
  }
  return *png;
}

/// Writes the picture `svg` (or, for kHtml, the document as it is) to `out` atomically, in
/// the format picture_format() chose (not a video: write_video()).
inline void write_picture(const std::string& out, const std::string& doc, PictureFormat f) {
  atomic_write(out, f == PictureFormat::kPng ? svg_to_png(doc) : doc);
}

/// How a video is made: frames per second and the width of a frame [px] (even: H.264 needs it).
struct VideoOptions {
  double fps = 15;
  int width_px = 960;
};

/// A video of the frames that `render(sink)` hands to sink(k, svg): each rasterised by
/// rsvg-convert, then joined by ffmpeg (H.264 in MP4, yuv420p, for players and slides; a GIF
/// with a palette made from the frames), written to `out` atomically. Both tools are looked up
/// before the first frame is drawn; nothing is written when either is missing or fails.
/// Returns the number of frames.
inline int write_video(
    const std::string& out, PictureFormat f, const VideoOptions& o,
    const std::function<int(const std::function<void(int, const std::string&)>&)>& render) {
  const TempDir tmp;
  const fs::path log = tmp.path() / "tools.log";
  // both tools before any work: a missing one is a clear error at once
  (void)run_tool({"ffmpeg", "-version"}, log, "ffmpeg", "--animate --out *.mp4|*.gif needs it");
  (void)run_tool({"rsvg-convert", "--version"}, log, "librsvg2-bin",
                 "--animate --out *.mp4|*.gif needs it");
  const int frames = render([&](int k, const std::string& svg) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    const fs::path frame_svg = tmp.path() / "frame.svg";
    atomic_write(frame_svg, svg);
    rasterise(frame_svg, tmp.path() / name, 1.0, o.width_px, log);
  });
  if (frames <= 0) {
    throw IoError("the run has no frames to make a video of");
  }
  const fs::path video = tmp.path() / (f == PictureFormat::kMp4 ? "video.mp4" : "video.gif");
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", o.fps);
  std::vector<std::string> args = {
      "ffmpeg",    "-nostdin", "-y",
      "-loglevel", "error",    "-framerate",
      fps,         "-i",       (tmp.path() / "frame_%06d.png").string()};
  if (f == PictureFormat::kMp4) {
    // H.264 needs even sides; +faststart puts the index first (plays while it loads)
    args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white", "-c:v", "libx264",
                             "-pix_fmt", "yuv420p", "-movflags", "+faststart"});
  } else {
    args.insert(args.end(), {"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse",
                             "-loop", "0"});
  }
  args.push_back(video.string());
  const int st = run_tool(args, log, "ffmpeg", "--animate --out *.mp4|*.gif needs it");
  const auto bytes = read_file(video);
  if (st != 0 || !bytes || bytes->empty()) {
    throw IoError("ffmpeg failed to make " + out + " (exit status " + std::to_string(st) +
                  "): " + log_tail(log));
  }
  atomic_write(out, *bytes);
  return frames;
}

}  // namespace vpfsim
