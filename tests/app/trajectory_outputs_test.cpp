// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Trajectory outputs at scale (issue #21), end to end on the vpfsim executable:
// --trajectory-period keeps each robot's first row, every k-th tick and its last row;
// --compress zstd writes trajectories/seed_NNNNNN.csv.zst, a standard frame of exactly the
// bytes of the plain run (checked with Debian's zstd CLI), deterministic across --jobs; render,
// merge and --resume take either kind, and --resume refuses a different setting.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "vpfsim_process.hpp"

namespace vpf {
namespace {

using namespace e2e;  // NOLINT(google-build-using-namespace): the helpers of every test here

/// `zstd -d -c FILE` (the reference decoder, not ours), or "<zstd failed>".
std::string zstd_cli_decompress(const fs::path& file) {
  const std::string cmd = "zstd -q -d -c '" + file.string() + "' 2>/dev/null";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return "<zstd failed>";
  }
  std::string out;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) {
    out.append(buf, n);
  }
  return ::pclose(p) == 0 ? out : "<zstd failed>";
}

/// The tick column (the last) of a trajectory row.
long long tick_of(const std::string& row) {
  return std::stoll(row.substr(row.rfind(',') + 1));
}

TEST_F(VpfsimE2E, TrajectoryPeriodKeepsTheFirstEveryKthAndTheLastRow) {
  const auto args = cat(kShort, {"--seeds", "0:3", "--quiet", "--no-pictures"});
  ASSERT_EQ(run(cat(args, {"--out", "all"}), dir_).status, 0);
  // 0.7 s of 0.1 s ticks: every 7th tick (t_max 25 s ends at tick 249, not a multiple)
  const Result r = run(cat(args, {"--trajectory-period", "0.7", "--out", "sub"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  // the run itself is unchanged
  EXPECT_EQ(slurp(dir_ / "sub" / "summary.csv"), slurp(dir_ / "all" / "summary.csv"));
  EXPECT_EQ(slurp(dir_ / "sub" / "robots.csv"), slurp(dir_ / "all" / "robots.csv"));
  bool some_last_not_a_multiple = false;
  for (const char* seed : {"seed_000000.csv", "seed_000001.csv", "seed_000002.csv"}) {
    const auto all = lines_of(slurp(dir_ / "all" / "trajectories" / seed));
    const auto sub = lines_of(slurp(dir_ / "sub" / "trajectories" / seed));
    ASSERT_GT(all.size(), 2U);
    const long long last = tick_of(all.back());
    some_last_not_a_multiple = some_last_not_a_multiple || last % 7 != 0;
    std::vector<std::string> want = {all[0]};  // the header
    for (std::size_t i = 1; i < all.size(); ++i) {
      const long long t = tick_of(all[i]);
      if (t % 7 == 0 || t == last) {
        want.push_back(all[i]);
      }
    }
    EXPECT_EQ(sub, want) << seed;
    // every robot: the first row is tick 0, the last the final tick
    std::map<std::string, std::pair<long long, long long>> span;  // robot -> first, last tick
    for (std::size_t i = 1; i < sub.size(); ++i) {
      const std::string robot = fields_of(sub[i])[1];
      const auto it = span.emplace(robot, std::make_pair(tick_of(sub[i]), 0LL)).first;
      it->second.second = tick_of(sub[i]);
    }
    EXPECT_EQ(span.size(), 3U) << seed;
    for (const auto& [robot, ticks] : span) {
      EXPECT_EQ(ticks.first, 0) << seed << " robot " << robot;
      EXPECT_EQ(ticks.second, last) << seed << " robot " << robot;
    }
  }
  EXPECT_TRUE(some_last_not_a_multiple) << "no seed tests the final row: choose another period";
  const std::string manifest = slurp(dir_ / "sub" / "manifest.json");
  EXPECT_NE(manifest.find("\"trajectory_period_s\": 0.7,"), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\"trajectory_every_ticks\": 7,"), std::string::npos);
  // resuming with another period (or without one) is refused, naming the setting
  for (const auto& other :
       std::vector<std::vector<std::string>>{{"--trajectory-period", "1"}, {}}) {
    const Result again = run(cat(cat(args, {"--out", "sub", "--resume"}), other), dir_);
    EXPECT_EQ(again.status, 2) << again.err;
    EXPECT_NE(again.err.find("--resume: --trajectory-period differs"), std::string::npos)
        << again.err;
    EXPECT_NE(again.err.find("there: every 7 ticks, now: every "), std::string::npos) << again.err;
  }
  // the same period resumes: nothing to redo, the same bytes
  const auto before = outputs(dir_ / "sub");
  ASSERT_EQ(run(cat(args, {"--trajectory-period", "0.7", "--out", "sub", "--resume"}), dir_).status,
            0);
  EXPECT_EQ(outputs(dir_ / "sub"), before);
}

TEST_F(VpfsimE2E, BadTrajectoryPeriodOrCompressionExitsTwoAndWritesNothing) {
  const std::vector<std::vector<std::string>> cases = {
      {"--trajectory-period", "0"},
      {"--trajectory-period", "-1"},
      {"--trajectory-period", "0.25"},
      {"--trajectory-period", "0.05"},
      {"--trajectory-period", "abc"},
      {"--trajectory-period", "inf"},
      {"--compress", "gzip"},
      {"--no-trajectories", "--compress", "zstd"},
      {"--no-trajectories", "--trajectory-period", "1"},
  };
  for (const auto& c : cases) {
    const Result r = run(cat(cat(kShort, {"--seeds", "0:2", "--out", "x"}), c), dir_);
    EXPECT_EQ(r.status, 2) << c[0] << " " << c.back() << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("vpfsim: error: ", 0), 0U) << r.err;
    EXPECT_NE(r.err.find(c[0] == "--no-trajectories" ? c[1] : c[0]), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir_)) << c[0] << " " << c.back();
  }
  const Result r = run(cat(kShort, {"--trajectory-period", "0.25", "--out", "x"}), dir_);
  EXPECT_NE(r.err.find("run.control_period is 0.1 s"), std::string::npos) << r.err;
  // slurm takes them too, and checks them the same way
  EXPECT_EQ(
      run({"slurm", "--scenario", "narrow_passage", "--tasks", "2", "--trajectory-period", "0.25"},
          dir_)
          .status,
      2);
  const Result s = run({"slurm", "--scenario", "narrow_passage", "--tasks", "2",
                        "--trajectory-period", "1", "--compress", "zstd", "--out", "camp"},
                       dir_);
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.out.find("--trajectory-period '1' --compress 'zstd'"), std::string::npos) << s.out;
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(VpfsimE2E, ZstdTrajectoriesAreTheCsvBytesAndDeterministicAcrossJobs) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--quiet"});
  ASSERT_EQ(run(cat(args, {"--jobs", "2", "--out", "csv"}), dir_).status, 0);
  const Result a = run(cat(args, {"--compress", "zstd", "--jobs", "1", "--out", "z1"}), dir_);
  const Result b = run(cat(args, {"--compress", "zstd", "--jobs", "2", "--out", "z2"}), dir_);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_TRUE(same_outputs(dir_ / "z1", dir_ / "z2"));
  EXPECT_EQ(count_files(dir_ / "z1" / "trajectories", ".csv.zst"), 4);
  EXPECT_EQ(count_files(dir_ / "z1" / "trajectories", ".csv"), 0);
  for (int s = 0; s < 4; ++s) {
    const std::string stem = "seed_00000" + std::to_string(s);
    const fs::path zst = dir_ / "z1" / "trajectories" / (stem + ".csv.zst");
    const std::string plain = slurp(dir_ / "csv" / "trajectories" / (stem + ".csv"));
    EXPECT_EQ(zstd_cli_decompress(zst), plain) << zst;
    EXPECT_LT(fs::file_size(zst) * 2, plain.size()) << zst;
  }
  // everything else is the plain run's, the first seed's picture too
  for (const char* f : {"summary.csv", "robots.csv", "pictures/seed_000000.svg"}) {
    EXPECT_EQ(slurp(dir_ / "z1" / f), slurp(dir_ / "csv" / f)) << f;
  }
  EXPECT_NE(slurp(dir_ / "z1" / "manifest.json").find("\"trajectory_compression\": \"zstd\""),
            std::string::npos);
  // with a period as well: the frame of the subsampled CSV
  ASSERT_EQ(run(cat(args, {"--trajectory-period", "1", "--out", "p"}), dir_).status, 0);
  ASSERT_EQ(run(cat(args, {"--trajectory-period", "1", "--compress", "zstd", "--out", "pz"}), dir_)
                .status,
            0);
  EXPECT_EQ(zstd_cli_decompress(dir_ / "pz" / "trajectories" / "seed_000003.csv.zst"),
            slurp(dir_ / "p" / "trajectories" / "seed_000003.csv"));
}

TEST_F(VpfsimE2E, RenderMergeAndResumeTakeZstdTrajectories) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--quiet", "--compress", "zstd"});
  ASSERT_EQ(run(cat(kShort, {"--seeds", "0:4", "--quiet", "--out", "csv"}), dir_).status, 0);
  ASSERT_EQ(run(cat(args, {"--out", "whole"}), dir_).status, 0);
  // render: the first seed and a chosen one, still and animated, as from the plain run
  for (const auto& extra :
       std::vector<std::vector<std::string>>{{}, {"--seed", "2"}, {"--seed", "3", "--animate"}}) {
    const std::string name = extra.empty() ? "first" : extra[1];
    const std::string ext = extra.size() > 2 ? ".html" : ".svg";
    const Result z = run(cat({"render", "--run", "whole", "--out", "z" + name + ext}, extra), dir_);
    const Result c = run(cat({"render", "--run", "csv", "--out", "c" + name + ext}, extra), dir_);
    ASSERT_EQ(z.status, 0) << z.err;
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_EQ(slurp(dir_ / ("z" + name + ext)), slurp(dir_ / ("c" + name + ext))) << name;
  }
  // merge: shards of zstd runs carry their .csv.zst files through, byte for byte
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(run(cat(args, {"--shard", std::to_string(k) + "/2", "--out",
                             "shards/" + std::to_string(k)}),
                  dir_)
                  .status,
              0);
  }
  const Result m = run({"merge", "shards/0", "shards/1", "--out", "merged", "-q"}, dir_);
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_TRUE(same_outputs(dir_ / "whole", dir_ / "merged"));
  EXPECT_NE(slurp(dir_ / "merged" / "manifest.json").find("\"trajectory_compression\": \"zstd\""),
            std::string::npos);
  // a plain shard does not merge with a zstd one
  ASSERT_EQ(
      run(cat(kShort, {"--seeds", "0:4", "--quiet", "--shard", "1/2", "--out", "plain1"}), dir_)
          .status,
      0);
  const Result mixed = run({"merge", "shards/0", "plain1", "--out", "mixed"}, dir_);
  EXPECT_EQ(mixed.status, 2) << mixed.err;
  EXPECT_NE(mixed.err.find("trajectory_compression"), std::string::npos) << mixed.err;
  EXPECT_FALSE(fs::exists(dir_ / "mixed"));
  // resume: a crashed seed is redone, the finished .csv.zst seeds are kept
  const Result crashed = run(cat(args, {"--out", "part"}), dir_, {{"VPFSIM_TEST_CRASH_SEED", "1"}});
  ASSERT_EQ(crashed.status, 3) << crashed.err;
  EXPECT_FALSE(fs::exists(dir_ / "part" / "trajectories" / "seed_000001.csv.zst"));
  const Result resumed =
      run(cat(kShort, {"--seeds", "0:4", "--compress", "zstd", "--out", "part", "--resume"}), dir_);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("3 seeds from the previous run"), std::string::npos) << resumed.out;
  EXPECT_TRUE(same_outputs(dir_ / "whole", dir_ / "part"));
  // a damaged .csv.zst is not trusted: that seed is redone
  {
    std::ofstream(dir_ / "part" / "trajectories" / "seed_000002.csv.zst",
                  std::ios::binary | std::ios::app)
        << "x";
  }
  const Result repaired =
      run(cat(kShort, {"--seeds", "0:4", "--compress", "zstd", "--out", "part", "--resume"}), dir_);
  ASSERT_EQ(repaired.status, 0) << repaired.err;
  EXPECT_NE(repaired.out.find("3 seeds from the previous run"), std::string::npos) << repaired.out;
  EXPECT_TRUE(same_outputs(dir_ / "whole", dir_ / "part"));
  // resuming without --compress (or a plain run with it) is refused, naming the setting
  const Result plain = run(cat(kShort, {"--seeds", "0:4", "--out", "part", "--resume"}), dir_);
  EXPECT_EQ(plain.status, 2) << plain.err;
  EXPECT_NE(plain.err.find("--resume: --compress differs from the run in"), std::string::npos)
      << plain.err;
  EXPECT_NE(plain.err.find("(there: zstd, now: none)"), std::string::npos) << plain.err;
  const Result other = run(cat(args, {"--out", "csv", "--resume"}), dir_);
  EXPECT_EQ(other.status, 2) << other.err;
  EXPECT_NE(other.err.find("(there: none, now: zstd)"), std::string::npos) << other.err;
  // --overwrite of a zstd run by a plain one leaves only .csv files
  ASSERT_EQ(
      run(cat(kShort, {"--seeds", "0:4", "--quiet", "--out", "part", "--overwrite"}), dir_).status,
      0);
  EXPECT_EQ(count_files(dir_ / "part" / "trajectories", ".csv.zst"), 0);
  EXPECT_TRUE(same_outputs(dir_ / "csv", dir_ / "part"));
}

}  // namespace
}  // namespace vpf
