// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// End-to-end tests of vpfsim as people use it (issue #26): what the outputs say (seed, name and
// tick in trajectories, decimal times, empty formation errors without a slot, the per-robot
// delivery fraction, the binary's identity in the table, no lock left behind), `vpfsim show`,
// the usage and the suggestions of bad command lines and scenarios, and the pictures.

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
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
  // robots.csv: the leader's formation columns are empty too
  for (const auto& l : lines_of(slurp(dir_ / "a" / "robots.csv"))) {
    const auto f = fields_of(l);
    if (f[3] == "leader") {
      EXPECT_EQ(f[10] + f[11] + f[12] + f[13], "") << l;
    }
  }
  // the summary's delivery fraction is robots_succeeded / robots
  const auto summary = lines_of(slurp(dir_ / "a" / "summary.csv"));
  ASSERT_EQ(summary.size(), 3U);
  EXPECT_EQ(fields_of(summary[0]).back(), "robots_delivered_fraction");
  for (std::size_t i = 1; i < summary.size(); ++i) {
    const auto f = fields_of(summary[i] + ",");  // getline drops a last empty field
    const double want = std::stod(f[8]) / std::stod(f[7]);
    EXPECT_DOUBLE_EQ(std::stod(f[16]), want) << summary[i];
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

}  // namespace
}  // namespace vpf
