// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// End-to-end tests of vpfsim as people use it (issue #26): what the outputs say (seed, name and
// tick in trajectories, decimal times, empty formation errors without a slot, the per-robot
// delivery fraction, the binary's identity in the table, no lock left behind), `vpfsim show`,
// the usage and the suggestions of bad command lines and scenarios, and the pictures.

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "vpfsim_process.hpp"

#include <unistd.h>

namespace vpf {
namespace {

using namespace e2e;  // NOLINT(google-build-using-namespace): the helpers of every test here

/// "23.4" for 234 ticks of 0.1 s: the decimal text the trajectory must show.
std::string tenths(long long ticks) {
  const std::string whole = std::to_string(ticks / 10);
  return ticks % 10 == 0 ? whole : whole + "." + std::to_string(ticks % 10);
}

/// Every file named `name` under `d`.
std::vector<fs::path> find_named(const fs::path& d, const std::string& name) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    if (e.path().filename() == name) {
      out.push_back(e.path());
    }
  }
  return out;
}

TEST_F(VpfsimE2E, TrajectoriesNameTheSeedTheRobotAndTheTick) {
  const Result a = run(cat(kShort, {"--seeds", "3:5", "--jobs", "2", "--out", "a"}), dir_);
  ASSERT_EQ(a.status, 0) << a.err;
  const auto traj = lines_of(slurp(dir_ / "a" / "trajectories" / "seed_000004.csv"));
  ASSERT_GT(traj.size(), 100U);
  EXPECT_EQ(traj[0],
            "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
            "formation_error_m,formation_error_rad,target,seed,name,tick");
  // the names as robots.csv has them
  std::map<std::string, std::string> names;
  for (const auto& l : lines_of(slurp(dir_ / "a" / "robots.csv"))) {
    const auto f = fields_of(l);
    if (f[0] == "4") {
      names[f[1]] = f[2];
    }
  }
  ASSERT_EQ(names.size(), 3U);
  int leader_rows = 0, follower_rows = 0;
  for (std::size_t i = 1; i < traj.size(); ++i) {
    const auto f = fields_of(traj[i]);
    ASSERT_EQ(f.size(), 16U) << traj[i];
    EXPECT_EQ(f[13], "4") << traj[i];
    EXPECT_EQ(f[14], names[f[1]]) << traj[i];
    const long long tick = std::stoll(f[15]);
    // time from the integer tick: 23.4, never 23.400000000000002
    EXPECT_EQ(f[0], tenths(tick)) << traj[i];
    if (f[12] == "-1") {
      ++leader_rows;  // no slot: no formation error, not a zero one
      EXPECT_EQ(f[10], "") << traj[i];
      EXPECT_EQ(f[11], "") << traj[i];
    } else {
      ++follower_rows;
      EXPECT_NE(f[10], "") << traj[i];
      EXPECT_NE(f[11], "") << traj[i];
    }
  }
  EXPECT_GT(leader_rows, 0);
  EXPECT_GT(follower_rows, 0);
  // robots.csv: the leader's formation columns are empty too; its times (stopped, waited,
  // still) are whole ticks and print as such: 22.9, never 22.900000000000002
  const auto whole_ticks = [](const std::string& x) {
    const std::size_t dot = x.find('.');
    return !x.empty() && (dot == std::string::npos || x.size() - dot - 1 == 1);
  };
  int robot_rows = 0;
  for (const auto& l : lines_of(slurp(dir_ / "a" / "robots.csv"))) {
    const auto f = fields_of(l);
    if (f[3] == "leader") {
      EXPECT_EQ(f[10] + f[11] + f[12] + f[13], "") << l;
    }
    if (f[0] != "seed") {
      ++robot_rows;
      EXPECT_TRUE(whole_ticks(f[5])) << l;   // time_s
      EXPECT_TRUE(whole_ticks(f[16])) << l;  // waiting_time_s
      EXPECT_TRUE(whole_ticks(f[18])) << l;  // longest_still_s
    }
  }
  EXPECT_EQ(robot_rows, 6);
  // the summary's delivery fraction is robots_succeeded / robots
  const auto summary = lines_of(slurp(dir_ / "a" / "summary.csv"));
  ASSERT_EQ(summary.size(), 3U);
  EXPECT_EQ(fields_of(summary[0])[17], "robots_delivered_fraction");
  EXPECT_EQ(fields_of(summary[0]).back(), "deliveries_per_hour");
  for (std::size_t i = 1; i < summary.size(); ++i) {
    const auto f = fields_of(summary[i] + ",");  // getline drops a last empty field
    const double want = std::stod(f[8]) / std::stod(f[7]);
    EXPECT_DOUBLE_EQ(std::stod(f[17]), want) << summary[i];
    // and its deliveries per hour are pallets_delivered over the run's time
    EXPECT_DOUBLE_EQ(std::stod(f[18]), std::stod(f[6]) * 3600.0 / std::stod(f[2])) << summary[i];
    EXPECT_TRUE(whole_ticks(f[2])) << summary[i];   // time_s
    EXPECT_TRUE(whole_ticks(f[14])) << summary[i];  // waiting_time_s
  }
  // the table ends with the identity of the binary that made the numbers (as the manifest)
  EXPECT_NE(a.out.find("\n  binary         vpf "), std::string::npos) << a.out;
  const std::string manifest = slurp(dir_ / "a" / "manifest.json");
  const std::size_t at = manifest.find("\"executable_sha256\": \"sha256:");
  ASSERT_NE(at, std::string::npos);
  const std::string sha_prefix = manifest.substr(at + 22, 23);
  EXPECT_NE(a.out.find("executable " + sha_prefix), std::string::npos) << a.out << sha_prefix;
  EXPECT_NE(a.out.find("robots         "), std::string::npos) << a.out;

  // the same bytes with one job; and the renderer reads the new files
  const Result b =
      run(cat(kShort, {"--seeds", "3:5", "--jobs", "1", "--quiet", "--out", "b"}), dir_);
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_TRUE(same_outputs(dir_ / "a", dir_ / "b"));
  const Result r = run({"render", "--run", "a", "--seed", "4", "--out", "r.svg"}, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(dir_ / "r.svg").find("<svg"), std::string::npos);
}

TEST_F(VpfsimE2E, NoLockIsLeftBehind) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--quiet"});
  // a clean run, a resumed one, a merge, a compare
  ASSERT_EQ(run(cat(args, {"--out", "clean"}), dir_).status, 0);
  ASSERT_EQ(run(cat(args, {"--out", "clean", "--resume"}), dir_).status, 0);
  ASSERT_EQ(run(cat(args, {"--shard", "0/2", "--out", "s0"}), dir_).status, 0);
  ASSERT_EQ(run(cat(args, {"--shard", "1/2", "--out", "s1"}), dir_).status, 0);
  ASSERT_EQ(run({"merge", "s0", "s1", "--out", "merged", "--quiet"}, dir_).status, 0);
  ASSERT_EQ(run({"compare", "--scenarios", "wall", "--controllers", "vpf,apf", "--seeds", "0:1",
                 "--set", "termination.t_max=5", "--quiet", "--out", "cmp"},
                dir_)
                .status,
            0);
  EXPECT_EQ(find_named(dir_, ".lock"), std::vector<fs::path>{});
  // killed with -9 (which leaves the lock: nothing runs at a SIGKILL), then resumed
  const Proc k =
      spawn(cat(args, {"--out", "killed"}), dir_, {{"VPFSIM_TEST_SEED_DELAY_MS", "400"}});
  ::usleep(600000);
  ::kill(k.pid, SIGKILL);
  (void)wait_for(k);
  ASSERT_EQ(run(cat(args, {"--out", "killed", "--resume"}), dir_).status, 0);
  // stopped by SIGTERM
  const Proc t =
      spawn(cat(args, {"--out", "stopped"}), dir_, {{"VPFSIM_TEST_SEED_DELAY_MS", "400"}});
  ::usleep(600000);
  ::kill(t.pid, SIGTERM);
  EXPECT_EQ(wait_for(t).status, 128 + SIGTERM);
  EXPECT_EQ(find_named(dir_, ".lock"), std::vector<fs::path>{});
}

TEST_F(VpfsimE2E, ShowPrintsTheBuiltInFileByteForByteAndItRuns) {
  const Result s = run({"show", "narrow_passage"}, dir_);
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(s.out, slurp(fs::path(VPF_SOURCE_DIR) / "data" / "scenarios" / "narrow_passage.toml"));
  EXPECT_NE(s.err.find("save it as narrow_passage.toml"), std::string::npos) << s.err;
  // saved under its name it is the same scenario: the same hash as the built-in one
  fs::create_directories(dir_ / "copy");
  { std::ofstream(dir_ / "copy" / "narrow_passage.toml", std::ios::binary) << s.out; }
  const auto args = std::vector<std::string>{"--seeds", "0",     "--no-trajectories",
                                             "--quiet", "--set", "termination.t_max=2"};
  ASSERT_EQ(run(cat({"--scenario", "narrow_passage", "--out", "builtin"}, args), dir_).status, 0);
  const Result c =
      run(cat({"--scenario", "copy/narrow_passage.toml", "--out", "copied"}, args), dir_);
  ASSERT_EQ(c.status, 0) << c.err;
  const auto hash = [](const std::string& manifest) {
    const std::size_t at = manifest.find("\"hash\": \"fnv1a64:");
    return at == std::string::npos ? std::string("none") : manifest.substr(at, 34);
  };
  EXPECT_EQ(hash(slurp(dir_ / "builtin" / "manifest.json")),
            hash(slurp(dir_ / "copied" / "manifest.json")));
  EXPECT_EQ(slurp(dir_ / "builtin" / "summary.csv"), slurp(dir_ / "copied" / "summary.csv"));
  // a name that is not built in: exit 2 and the nearest one
  const Result bad = run({"show", "narow_passage"}, dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("did you mean 'narrow_passage'?"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
}

TEST_F(VpfsimE2E, NoArgumentsPrintTheUsageAndExitTwo) {
  const Result r = run({}, dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("Usage:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--scenario"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Exit status"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("error"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(VpfsimE2E, MistypedNamesGetTheNearestKnownOne) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      // an option (in the order typed: the old message listed `narrow_passage --scenaro`)
      {{"--scenaro", "narrow_passage"}, "unknown option '--scenaro'; did you mean '--scenario'?"},
      {{"--scenario", "narrow_passage", "--seed", "0:2"}, "did you mean '--seeds'?"},
      // an option of a subcommand, also when a required one then seems missing
      {{"render", "--runn", "x", "--out", "y.svg"},
       "unknown option '--runn'; did you mean '--run'?"},
      // a subcommand
      {{"lst"}, "unexpected argument 'lst'; did you mean 'list'?"},
      {{"comapre", "--out", "x"}, "did you mean 'compare'?"},
      // a scenario name and a controller
      {{"--scenario", "narow_passage"}, "did you mean 'narrow_passage'?"},
      {{"--scenario", "narrow_passage", "--controller", "vfp"}, "did you mean 'vpf'?"},
      // a key in --set, and one with no near miss lists the table's keys
      {{"--scenario", "narrow_passage", "--set", "controller.kt=0.3"}, "did you mean 'k_t'?"},
      {{"--scenario", "narrow_passage", "--set", "termination.zzzzzz=1"}, "(keys here: "},
      {{"--scenario", "narrow_passage", "--set", "termination.mode=\"papre\""},
       "did you mean \"paper\"?"},
  };
  for (const auto& [args, want] : cases) {
    const Result r = run(cat(args, {"--quiet"}), dir_);
    EXPECT_EQ(r.status, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << args[0] << " " << args[1] << ": " << r.err;
  }
  // a key in a file
  std::string text = slurp(fs::path(VPF_SOURCE_DIR) / "data" / "scenarios" / "narrow_passage.toml");
  const std::size_t at = text.find("noise_sigma");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "noise_sigam");
  { std::ofstream(dir_ / "typo.toml", std::ios::binary) << text; }
  const Result f = run({"--scenario", "typo.toml", "--quiet"}, dir_);
  EXPECT_EQ(f.status, 2);
  EXPECT_NE(f.err.find("noise_sigam: unknown key; did you mean 'noise_sigma'?"), std::string::npos)
      << f.err;
  fs::remove(dir_ / "typo.toml");
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(VpfsimE2E, Utf8InCommentsAndStringsRunsAndKeysStayAscii) {
  std::string text = slurp(fs::path(VPF_SOURCE_DIR) / "data" / "scenarios" / "wall.toml");
  // a degree sign in a comment, accents in the description
  text = "# heading 90\xc2\xb0, caf\xc3\xa9 \xe2\x80\x94 \xf0\x9f\xa4\x96\n" + text;
  const std::size_t d = text.find("description = \"");
  ASSERT_NE(d, std::string::npos);
  text.insert(d + 15, "Mur \xc3\xa0 franchir: ");
  { std::ofstream(dir_ / "wall.toml", std::ios::binary) << text; }
  const Result r = run({"--scenario", "wall.toml", "--seeds", "0", "--set", "termination.t_max=2",
                        "--no-trajectories", "--quiet", "--out", "run"},
                       dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(dir_ / "run" / "manifest.json").find("Mur \xc3\xa0 franchir"), std::string::npos);
  // a non-ASCII key, bare or quoted, and bytes that are not UTF-8, are refused with a location
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"caf\xc3\xa9 = 1\n", "k1.toml:2:4: byte 0xC3 is not ASCII"},
      {"\"caf\xc3\xa9\" = 1\n", "k2.toml:2:5: byte 0xC3 is not ASCII (keys are ASCII"},
      {"# caf\xe9\n", "k3.toml:2:6: byte 0xE9 is not valid UTF-8"},
      {"x = \"\"\"a\\ \n\xc3\xa9\"\"\"\n", "k4.toml:3:1: byte 0xC3 is not ASCII and follows"},
  };
  int n = 0;
  for (const auto& [line, want] : bad) {
    const std::string name = "k" + std::to_string(++n) + ".toml";
    { std::ofstream(dir_ / name, std::ios::binary) << "# bad\n" << line << text; }
    const Result b = run({"--scenario", name, "--seeds", "0", "--quiet", "--out", "b"}, dir_);
    EXPECT_EQ(b.status, 2) << line;
    EXPECT_NE(b.err.find(want), std::string::npos) << line << ": " << b.err;
    EXPECT_FALSE(fs::exists(dir_ / "b"));
  }
}

TEST_F(VpfsimE2E, RefusedResumeNamesTheSettingWithBothValues) {
  const auto args = cat(kShort, {"--seeds", "0:2", "--quiet", "--no-trajectories"});
  ASSERT_EQ(run(cat(args, {"--out", "run"}), dir_).status, 0);
  const Result r =
      run(cat(args, {"--out", "run", "--resume", "--set", "controller.k_t=0.3"}), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("robots[0].params.k_t = 0.2 there, 0.3 now"), std::string::npos) << r.err;
  const Result t =
      run(cat(args, {"--out", "run", "--resume", "--set", "termination.t_max=30"}), dir_);
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find("termination.t_max = 25.0 there, 30.0 now"), std::string::npos) << t.err;
}

TEST_F(VpfsimE2E, RenderAndFieldWritePngAndRefuseOtherExtensions) {
  ASSERT_EQ(run(cat(kShort, {"--seeds", "0", "--quiet", "--out", "r"}), dir_).status, 0);
  const auto is_png = [](const std::string& bytes) {
    return bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
  };
  const Result r = run({"render", "--run", "r", "--out", "seed0.png"}, dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(is_png(slurp(dir_ / "seed0.png")));
  const Result f = run({"field", "--flow", "uniform+source", "--out", "flow.png"}, dir_);
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_TRUE(is_png(slurp(dir_ / "flow.png")));
  // the SVG is still the SVG
  ASSERT_EQ(run({"render", "--run", "r", "--out", "seed0.svg"}, dir_).status, 0);
  EXPECT_NE(slurp(dir_ / "seed0.svg").find("<svg"), std::string::npos);
  // anything else: exit 2, a clear message, nothing written
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"render", "--run", "r", "--out", "x.jpg"},
           {"render", "--run", "r", "--out", "x"},
           {"render", "--run", "r", "--animate", "--out", "x.png"},
           {"render", "--run", "r", "--animate", "--out", "x.avi"},
           {"render", "--run", "r", "--out", "x.mp4"},
           {"field", "--flow", "vortex", "--out", "x.pdf"},
           {"field", "--flow", "vortex", "--out", "x.html"}}) {
    const Result b = run(args, dir_);
    EXPECT_EQ(b.status, 2) << args.back() << ": " << b.err;
    EXPECT_NE(b.err.find("--out " + args.back() + ": "), std::string::npos) << b.err;
    EXPECT_NE(b.err.find("nothing was written"), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(dir_ / args.back())) << args.back();
  }
  // without rsvg-convert: a clear error (exit 1) and no file
  const Result m =
      run({"field", "--flow", "vortex", "--out", "v.png"}, dir_, {{"PATH", "/nonexistent"}});
  EXPECT_EQ(m.status, 1) << m.err;
  EXPECT_NE(m.err.find("librsvg2-bin"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(dir_ / "v.png"));
}

/// What the shell command `cmd` printed on stdout.
std::string shell_output(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n = 0; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) {
      out.append(buf, n);
    }
    ::pclose(p);
  }
  return out;
}

/// What ffprobe counts in a video: "codec,width,height,frames".
std::string probe(const fs::path& video) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" +
      video.string() + "' 2>&1";
  std::string out = shell_output(cmd);
  while (!out.empty() && (out.back() == '\n' || out.back() == ',')) {
    out.pop_back();
  }
  return out;
}

TEST_F(VpfsimE2E, AVideoOfNarrowPassageSeedZeroPlaysInMp4AndGif) {
  ASSERT_EQ(
      run({"--scenario", "narrow_passage", "--seeds", "0", "--quiet", "--out", "np"}, dir_).status,
      0);
  // 8 simulated seconds per second at 5 fps: a frame every 1.6 s of the run
  const Result mp4 = run({"render", "--run", "np", "--animate", "--speed", "8", "--fps", "5",
                          "--width", "320", "--out", "np.mp4"},
                         dir_);
  ASSERT_EQ(mp4.status, 0) << mp4.err;
  const std::size_t at = mp4.out.find(" frames at 5 fps");
  ASSERT_NE(at, std::string::npos) << mp4.out;
  const std::string frames = mp4.out.substr(mp4.out.find('(') + 1, at - mp4.out.find('(') - 1);
  // the seed runs about 27 s: some 17 frames of 1.6 s
  EXPECT_GE(std::stoi(frames), 10) << mp4.out;
  const std::string info = probe(dir_ / "np.mp4");
  EXPECT_EQ(info.substr(0, info.find(',')), "h264") << info;
  EXPECT_NE(info.find(",320,"), std::string::npos) << info;
  EXPECT_EQ(info.substr(info.rfind(',') + 1), frames) << info;  // every frame is in the video
  const Result gif = run({"render", "--run", "np", "--animate", "--speed", "8", "--fps", "5",
                          "--width", "240", "--out", "np.gif"},
                         dir_);
  ASSERT_EQ(gif.status, 0) << gif.err;
  const std::string ginfo = probe(dir_ / "np.gif");
  EXPECT_EQ(ginfo.substr(0, ginfo.find(',')), "gif") << ginfo;
  EXPECT_EQ(ginfo.substr(ginfo.rfind(',') + 1), frames) << ginfo;
  // a faster playback has fewer frames of the same run
  ASSERT_EQ(run({"render", "--run", "np", "--animate", "--speed", "16", "--fps", "5", "--width",
                 "240", "--out", "fast.gif"},
                dir_)
                .status,
            0);
  const std::string finfo = probe(dir_ / "fast.gif");
  EXPECT_LT(std::stoi(finfo.substr(finfo.rfind(',') + 1)), std::stoi(frames)) << finfo;
  // bad options and a missing ffmpeg: a clear error and nothing written
  for (const auto& [args, code, what] :
       std::vector<std::tuple<std::vector<std::string>, int, std::string>>{
           {{"--fps", "5", "--out", "x.svg"}, 2, "--fps and --width make a video"},
           {{"--fps", "0.5", "--out", "x.mp4"}, 2, "--fps must be"},
           {{"--width", "321", "--out", "x.mp4"}, 2, "--width must be an even"},
           {{"--speed", "-1", "--out", "x.mp4"}, 2, "--speed must be"}}) {
    const Result b = run(cat({"render", "--run", "np", "--animate"}, args), dir_);
    EXPECT_EQ(b.status, code) << b.err;
    EXPECT_NE(b.err.find(what), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(dir_ / args.back()));
  }
  const Result none = run({"render", "--run", "np", "--animate", "--out", "none.mp4"}, dir_,
                          {{"PATH", "/nonexistent"}});
  EXPECT_EQ(none.status, 1) << none.err;
  EXPECT_NE(none.err.find("install Debian's ffmpeg"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir_ / "none.mp4"));
}

/// Runs `command` under `script` (a pseudo-terminal: vpfsim's stderr is a terminal) in `cwd`;
/// what the terminal showed.
std::string on_a_terminal(const std::string& command, const fs::path& cwd) {
  const std::string line =
      "cd '" + cwd.string() + "' && script -qec \"" + command + "\" /dev/null 2>&1 </dev/null";
  return shell_output(line);
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST_F(VpfsimE2E, ProgressIsRedrawnOnATerminalOneLinePerSeedOnAPipeAndNothingQuiet) {
  if (std::system("script --version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no script(1) (util-linux) for a pseudo-terminal";
  }
  // seeds that take a while: the line is redrawn while they run, with their simulated time
  const std::string args = std::string(" --scenario narrow_passage --set termination.t_max=25") +
                           " --seeds 0:2 --jobs 1 --no-pictures";
  const std::string tty = on_a_terminal(
      "VPFSIM_TEST_SEED_DELAY_MS=1600 " + std::string(VPFSIM_EXE) + args + " --out tty", dir_);
  EXPECT_GE(count(tty, "\r\033[K[....................] 0/2 seeds"), 3U) << tty;
  EXPECT_NE(tty.find("1/2 seeds"), std::string::npos) << tty;
  EXPECT_NE(tty.find(" s simulated"), std::string::npos) << tty;
  EXPECT_NE(tty.find(" s elapsed"), std::string::npos) << tty;
  EXPECT_NE(tty.find("ETA "), std::string::npos) << tty;
  EXPECT_NE(tty.find("success rate"), std::string::npos) << tty;  // then the table
  // on a pipe: one plain line per finished seed, nothing redrawn
  const Result pipe = run(cat(kShort, {"--seeds", "0:3", "--no-pictures", "--out", "pipe"}), dir_);
  ASSERT_EQ(pipe.status, 0) << pipe.err;
  EXPECT_EQ(pipe.err.find('\r'), std::string::npos) << pipe.err;
  EXPECT_EQ(count(pipe.err, " seeds done (seed "), 3U) << pipe.err;
  EXPECT_NE(pipe.err.find("vpfsim: 3/3 seeds done (seed "), std::string::npos) << pipe.err;
  // --quiet: nothing at all, on a terminal neither
  const Result quiet = run(cat(kShort, {"--seeds", "0:2", "--quiet", "--out", "quiet"}), dir_);
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, "");
  const std::string tty_quiet =
      on_a_terminal(std::string(VPFSIM_EXE) + args + " --quiet --out tty_quiet", dir_);
  EXPECT_EQ(tty_quiet, "");
  // the progress never changes the outputs
  EXPECT_EQ(slurp(dir_ / "tty" / "summary.csv"), slurp(dir_ / "quiet" / "summary.csv"));
}

TEST_F(VpfsimE2E, ProgressOfManyRobotsCountsTheDeliveriesOfTheSeedsInFlight) {
  if (std::system("script --version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no script(1) (util-linux) for a pseudo-terminal";
  }
  // twenty robots abreast, each to its own goal across an empty hall
  std::string text =
      "description = \"twenty robots\"\n[world]\nmin = [0, 0]\nmax = [30, 44]\n"
      "[termination]\nt_max = 120\n";
  for (int i = 0; i < 20; ++i) {
    const std::string y = std::to_string(1.5 + 2 * i);
    text += "[[robots]]\nname = \"R" + std::to_string(i) +
            "\"\nrole = \"single\"\nstart = { x = 1.0, y = " + y + ", theta_deg = 0 }\ngoal = [" +
            std::to_string(8 + i) + ".0, " + y + "]\n";
  }
  std::ofstream(dir_ / "twenty.toml") << text;
  const std::string tty =
      on_a_terminal("VPFSIM_TEST_SEED_DELAY_MS=1500 " + std::string(VPFSIM_EXE) +
                        " --scenario twenty.toml --seeds 0:1 --no-pictures "
                        "--out many",
                    dir_);
  EXPECT_NE(tty.find(" s simulated, 20/20 delivered"), std::string::npos) << tty;
  // the robots of the seed's summary are those the line counted
  EXPECT_NE(slurp(dir_ / "many" / "summary.csv").find(",success,"), std::string::npos);
  // three robots: no count (the seed's own line says what happened)
  const std::string few = on_a_terminal(
      "VPFSIM_TEST_SEED_DELAY_MS=1500 " + std::string(VPFSIM_EXE) +
          " --scenario narrow_passage --set termination.t_max=25 --seeds 0:1 --no-pictures "
          "--out few",
      dir_);
  EXPECT_NE(few.find(" s simulated"), std::string::npos) << few;
  EXPECT_EQ(few.find(" delivered;"), std::string::npos) << few;
  EXPECT_EQ(few.find("/3 delivered"), std::string::npos) << few;
}

TEST_F(VpfsimE2E, CompareShowsWhichPairOfHowManyRuns) {
  if (std::system("script --version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no script(1) (util-linux) for a pseudo-terminal";
  }
  const std::string args =
      " compare --scenarios wall --controllers vpf,apf --seeds 0:1 --jobs 1 --out cmp_tty";
  const std::string tty =
      on_a_terminal("VPFSIM_TEST_SEED_DELAY_MS=1200 " + std::string(VPFSIM_EXE) + args, dir_);
  EXPECT_NE(tty.find("\r\033[Kpair 1/2 wall / vpf: [....................] 0/1 seeds"),
            std::string::npos)
      << tty;
  EXPECT_NE(tty.find("\r\033[Kpair 2/2 wall / apf: ["), std::string::npos) << tty;
  EXPECT_NE(tty.find(" s elapsed"), std::string::npos) << tty;
  EXPECT_NE(tty.find("| scenario | controller |"), std::string::npos) << tty;  // compare's table
  EXPECT_EQ(tty.find("success rate"), std::string::npos) << tty;               // and not a run's
  // on a pipe: a line per pair and per finished seed, each naming the pair
  const Result pipe = run({"compare", "--scenarios", "wall", "--controllers", "vpf,apf", "--seeds",
                           "0:2", "--jobs", "1", "--out", "cmp_pipe"},
                          dir_);
  ASSERT_EQ(pipe.status, 0) << pipe.err;
  EXPECT_EQ(pipe.err.find('\r'), std::string::npos) << pipe.err;
  EXPECT_NE(pipe.err.find("vpfsim compare: pair 1/2: wall / vpf\n"), std::string::npos) << pipe.err;
  EXPECT_NE(pipe.err.find("vpfsim: pair 2/2 wall / apf: 2/2 seeds done (seed 1: "),
            std::string::npos)
      << pipe.err;
  EXPECT_EQ(count(pipe.err, " seeds done (seed "), 4U) << pipe.err;
  const Result quiet = run({"compare", "--scenarios", "wall", "--controllers", "vpf", "--seeds",
                            "0:1", "--quiet", "--out", "cmp_quiet"},
                           dir_);
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, "");
}

/// The rows of a CSV text (strict, as vpfsim writes them: no quoted commas in these files).
std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::string line = text.substr(start, nl - start);
    std::vector<std::string> row;
    std::size_t a = 0;
    for (std::size_t c = line.find(',');; c = line.find(',', a)) {
      row.push_back(line.substr(a, c == std::string::npos ? std::string::npos : c - a));
      if (c == std::string::npos) {
        break;
      }
      a = c + 1;
    }
    rows.push_back(row);
    start = nl == std::string::npos ? text.size() : nl + 1;
  }
  return rows;
}

TEST_F(VpfsimE2E, SweepRunsTheGridAndAddsTheKeysToTheTablesAndAPlot) {
  const Result r = run(
      {"compare", "--scenarios", "wall", "--controllers", "vpf", "--seeds", "0:2", "--sweep",
       "controller.k_t=0.1,0.4", "--sweep", "controller.v_max=0.3,0.5", "--quiet", "--out", "sw"},
      dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = csv_rows(slurp(dir_ / "sw" / "compare.csv"));
  ASSERT_EQ(rows.size(), 5U);  // header + a 2 x 2 grid
  const std::size_t n = rows[0].size();
  ASSERT_GE(n, 2U);
  EXPECT_EQ(rows[0][n - 2], "controller.k_t");
  EXPECT_EQ(rows[0][n - 1], "controller.v_max");
  EXPECT_EQ(rows[0][0], "scenario");  // the columns before stay where they were
  const std::vector<std::pair<std::string, std::string>> grid = {
      {"0.1", "0.3"}, {"0.1", "0.5"}, {"0.4", "0.3"}, {"0.4", "0.5"}};
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(rows[i + 1][n - 2], grid[i].first);
    EXPECT_EQ(rows[i + 1][n - 1], grid[i].second);
  }
  // each point is an ordinary run, the same as running it with --set
  const Result direct =
      run({"--scenario", "wall", "--seeds", "0:2", "--set", "controller.k_t=0.4", "--set",
           "controller.v_max=0.3", "--no-trajectories", "--quiet", "--out", "direct"},
          dir_);
  ASSERT_EQ(direct.status, 0) << direct.err;
  const fs::path point =
      dir_ / "sw" / "runs" / "wall" / "vpf" / "controller.k_t=0.4,controller.v_max=0.3";
  EXPECT_EQ(slurp(point / "summary.csv"), slurp(dir_ / "direct" / "summary.csv"));
  // a slower robot takes longer: the sweep measured what it says
  const auto col = std::find(rows[0].begin(), rows[0].end(), "time_median_s") - rows[0].begin();
  ASSERT_LT(static_cast<std::size_t>(col), n);
  const auto time = [&](std::size_t row) {
    return std::stod(rows[row][static_cast<std::size_t>(col)]);
  };
  EXPECT_GT(time(1), time(2));
  EXPECT_GT(time(3), time(4));
  const std::string md = slurp(dir_ / "sw" / "compare.md");
  EXPECT_NE(md.find("| scenario | controller | controller.k_t | controller.v_max | success"),
            std::string::npos)
      << md;
  const std::string svg = slurp(dir_ / "sw" / "compare_sweep.svg");
  EXPECT_NE(svg.find("Success rate vs controller.k_t"), std::string::npos);
  EXPECT_NE(svg.find("wall / vpf, controller.v_max = 0.5"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline "), 2U);  // one line per value of the second key
  EXPECT_EQ(std::system(
                ("xmllint --noout '" + (dir_ / "sw" / "compare_sweep.svg").string() + "'").c_str()),
            0);
}

TEST_F(VpfsimE2E, ABadSweepIsRefusedBeforeAnythingRuns) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--sweep", "controller.k_tt=0.1,0.2"}, "did you mean"},
      {{"--sweep", "controller.k_t=0.1,-1"}, "controller.k_t"},
      {{"--sweep", "controller.k_t"}, "expected KEY=a,b,c"},
      {{"--sweep", "controller.k_t=0.1,,0.2"}, "empty value"},
      {{"--sweep", "controller.k_t=0.1,0.1"}, "listed twice"},
      {{"--sweep", "controller.k_t=0.1", "--set", "controller.k_t=0.2"}, "also set by --set"},
      {{"--sweep", "controller.k_t=0.1", "--sweep", "controller.k_t=0.2"}, "given twice"},
      {{"--sweep", "controller.k_t=1", "--sweep", "controller.k_n=1", "--sweep",
        "controller.v_max=1"},
       "at most two"},
  };
  for (const auto& [extra, what] : cases) {
    const Result r = run(cat({"compare", "--scenarios", "wall", "--controllers", "vpf", "--seeds",
                              "0:1", "--out", "bad"},
                             extra),
                         dir_);
    EXPECT_EQ(r.status, 2) << extra[1] << ": " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << extra[1] << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << extra[1];
  }
}

}  // namespace
}  // namespace vpf
