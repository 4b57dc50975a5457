// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// End-to-end tests of the vpfsim executable on the real simulator (narrow_passage, a few seeds,
// short t_max): determinism across --jobs, kill -9 and --resume, crash isolation, bad usage,
// shards and merge, the Slurm defaults, and the default output directory.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "vpfsim_process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace vpf {
namespace {

using namespace e2e;  // NOLINT(google-build-using-namespace): the helpers of every test here

TEST_F(VpfsimE2E, HelpVersionAndList) {
  const Result h = run({"--help"}, dir_);
  EXPECT_EQ(h.status, 0);
  for (const char* s : {"--scenario", "--seeds", "--jobs", "--out", "--controller", "--set",
                        "--resume", "--overwrite", "--no-trajectories", "--shard", "--quiet",
                        "merge", "slurm", "list", "Exit status"}) {
    EXPECT_NE(h.out.find(s), std::string::npos) << s;
  }
  const Result v = run({"--version"}, dir_);
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out.rfind("vpfsim ", 0), 0U) << v.out;
  const Result l = run({"list"}, dir_);
  EXPECT_EQ(l.status, 0);
  EXPECT_NE(l.out.find("narrow_passage "), std::string::npos) << l.out;
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(VpfsimE2E, DeterministicAcrossJobs) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--quiet"});
  const Result a = run(cat(args, {"--jobs", "1", "--out", "j1"}), dir_);
  const Result b = run(cat(args, {"--jobs", "2", "--out", "j2"}), dir_);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_TRUE(a.out.empty()) << "--quiet printed: " << a.out;
  EXPECT_TRUE(same_outputs(dir_ / "j1", dir_ / "j2"));
  const auto summary = lines_of(slurp(dir_ / "j1" / "summary.csv"));
  ASSERT_EQ(summary.size(), 5U);
  EXPECT_EQ(summary[0].rfind("seed,outcome,time_s,collisions,min_clearance_m,", 0), 0U);
  for (std::size_t i = 1; i < summary.size(); ++i) {
    EXPECT_EQ(summary[i].rfind(std::to_string(i - 1) + ",", 0), 0U) << summary[i];
  }
  EXPECT_EQ(count_files(dir_ / "j1" / "trajectories", ".csv"), 4);
  EXPECT_EQ(lines_of(slurp(dir_ / "j1" / "trajectories" / "seed_000003.csv"))[0],
            "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
            "formation_error_m,formation_error_rad,target,seed,name,tick");
  const std::string manifest = slurp(dir_ / "j1" / "manifest.json");
  for (const char* key : {"\"canonical\"", "\"hash\": \"fnv1a64:", "\"vpf_version\"", "\"box2d\"",
                          "\"started_utc\"", "\"finished_utc\"", "\"seed_status\"", "\"wall_s\"",
                          "\"host\"", "\"status\": \"complete\"", "termination.t_max"}) {
    EXPECT_NE(manifest.find(key), std::string::npos) << key;
  }
}

// --threads (issue #21): the threads inside each seed change no output byte, with any --jobs;
// the manifest records them as part of the invocation only (a resume may use another count).
// The TSan stage of CI runs this test, so it also checks the workers for data races.
TEST_F(VpfsimE2E, DeterministicAcrossThreadsInsideASeed) {
  const auto args = cat(kShort, {"--seeds", "0:2", "--quiet"});
  const Result a = run(cat(args, {"--jobs", "1", "--out", "t1"}), dir_);
  const Result b = run(cat(args, {"--jobs", "1", "--threads", "2", "--out", "t2"}), dir_);
  const Result c = run(cat(args, {"--jobs", "2", "--threads", "3", "--out", "t3"}), dir_);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_TRUE(same_outputs(dir_ / "t1", dir_ / "t2"));
  EXPECT_TRUE(same_outputs(dir_ / "t1", dir_ / "t3"));
  EXPECT_NE(slurp(dir_ / "t2" / "manifest.json").find("\"threads\": 2"), std::string::npos);
  // resuming a finished run with another thread count is allowed and rewrites nothing
  const Result r =
      run(cat(args, {"--jobs", "1", "--threads", "1", "--out", "t2", "--resume"}), dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(same_outputs(dir_ / "t1", dir_ / "t2"));
  // without --jobs, jobs x threads fills the cores and no more
  const Result d = run(cat(args, {"--threads", "2", "--out", "t4"}), dir_);
  ASSERT_EQ(d.status, 0) << d.err;
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const int jobs = std::min(2, std::max(1, CPU_COUNT(&set) / 2));
  EXPECT_NE(slurp(dir_ / "t4" / "manifest.json").find("\"jobs\": " + std::to_string(jobs)),
            std::string::npos);
  const Result bad = run(cat(args, {"--threads", "-1", "--out", "bad"}), dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--threads"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

TEST_F(VpfsimE2E, AgvControllerAndTheCompareColumnsOfIssue8) {
  // --controller agv runs every robot, the follower too, on its floor trace
  const Result a = run({"--scenario", "transfer_1", "--controller", "agv", "--seeds", "0:2",
                        "--no-trajectories", "--quiet", "--out", "agv"},
                       dir_);
  ASSERT_EQ(a.status, 0) << a.err;
  const auto robots = lines_of(slurp(dir_ / "agv" / "robots.csv"));
  ASSERT_EQ(robots.size(), 7U);
  // the columns of issue #6 first, unchanged; the new ones appended
  EXPECT_EQ(robots[0],
            "seed,robot,name,role,outcome,time_s,path_length_m,min_clearance_static_m,"
            "min_clearance_robot_m,collisions,formation_rms_l_m,formation_max_l_m,"
            "formation_rms_psi_rad,formation_max_psi_rad,circulation_episodes,pallets_delivered,"
            "waiting_time_s,blocked,longest_still_s");
  for (std::size_t i = 1; i < robots.size(); ++i) {
    const auto f = fields_of(robots[i]);
    ASSERT_EQ(f.size(), 19U) << robots[i];
    EXPECT_EQ(f[4], "success") << robots[i];
    EXPECT_EQ(f[15], "1") << robots[i];
    // blocked is a flag (on the default real robot an AGV is sometimes held 20 s: transfer_1
    // has 3 such runs of 100)
    EXPECT_TRUE(f[17] == "0" || f[17] == "1") << robots[i];
  }
  EXPECT_EQ(lines_of(slurp(dir_ / "agv" / "summary.csv"))[0],
            "seed,outcome,time_s,collisions,min_clearance_m,path_length_m,pallets_delivered,"
            "robots,robots_succeeded,robots_stuck,robots_collided,robots_timed_out,"
            "circulation_episodes,crash_reason,waiting_time_s,robots_blocked,"
            "robots_circulation_failed,robots_delivered_fraction,deliveries_per_hour");

  // compare: the AGV waits at the station that appears on its trace; vpf goes around it
  const Result c = run({"compare", "--scenarios", "dynamic_obstacle", "--controllers", "vpf,agv",
                        "--seeds", "0:2", "--quiet", "--out", "cmp"},
                       dir_);
  ASSERT_EQ(c.status, 0) << c.err;
  const auto table = lines_of(slurp(dir_ / "cmp" / "compare.csv"));
  ASSERT_EQ(table.size(), 3U);
  const auto h = fields_of(table[0]);
  std::map<std::string, std::map<std::string, std::string>> row;
  for (std::size_t i = 1; i < table.size(); ++i) {
    const auto f = fields_of(table[i]);
    ASSERT_EQ(f.size(), h.size()) << table[i];
    for (std::size_t k = 0; k < h.size(); ++k) {
      row[f[1]][h[k]] = f[k];
    }
  }
  ASSERT_EQ(h.size(), 28U) << table[0];  // issue #17 appended 5, issue #20 1
  EXPECT_EQ(h[27], "deliveries_per_hour_mean");
  EXPECT_EQ(h[19], "waiting_mean_s");
  EXPECT_EQ(h[20], "blocked_runs");
  EXPECT_EQ(h[21], "blocked_robots");
  EXPECT_EQ(row["agv"]["blocked_runs"], "2");
  EXPECT_EQ(row["agv"]["blocked_robots"], "2");  // R0 only; R1's lane is clear
  // method.md §5.3's stuck rule (10 s still, any mode) fails the waiting AGV (README)
  EXPECT_EQ(row["agv"]["still_runs"], "2");
  EXPECT_EQ(row["agv"]["successes_method_stuck"], "0");
  EXPECT_EQ(row["vpf"]["successes_method_stuck"], "2");
  EXPECT_EQ(row["vpf"]["circulation_failed"], "0");
  EXPECT_EQ(row["agv"]["collisions"], "0");
  EXPECT_EQ(row["agv"]["pallets_delivered"], "4");  // X1 goes away at 90 s: late, but delivered
  EXPECT_GT(std::stod(row["agv"]["waiting_mean_s"]), 30.0);
  EXPECT_GT(std::stod(row["agv"]["time_median_s"]), 90.0);
  EXPECT_EQ(row["vpf"]["blocked_runs"], "0");
  EXPECT_LT(std::stod(row["vpf"]["waiting_mean_s"]), 5.0);
  EXPECT_LT(std::stod(row["vpf"]["time_median_s"]), 40.0);
  const std::string md = slurp(dir_ / "cmp" / "compare.md");
  EXPECT_NE(md.find("| waiting / robot [s] | blocked runs |"), std::string::npos) << md;
}

// Waits (up to 60 s) until a running vpfsim has written `n` seed records into `seeds`, so that
// a signal sent next lands mid-run.
void wait_for_records(const fs::path& seeds, int n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (count_files(seeds, ".csv") < n && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

TEST_F(VpfsimE2E, KillNineThenResumeIsByteIdentical) {
  const auto args = cat(kShort, {"--seeds", "0:8", "--jobs", "2", "--quiet"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  // slow the workers down so that the kill lands mid-run, with records half written
  const Proc p = spawn(cat(args, {"--out", "run"}), dir_, {{"VPFSIM_TEST_SEED_DELAY_MS", "400"}});
  const fs::path seeds = dir_ / "run" / "seeds";
  wait_for_records(seeds, 2);
  ASSERT_EQ(::kill(p.pid, SIGKILL), 0);
  EXPECT_EQ(wait_for(p).status, 128 + SIGKILL);
  // no orphan keeps writing after the kill
  const int done = count_files(seeds, ".csv");
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  EXPECT_EQ(count_files(seeds, ".csv"), done);
  EXPECT_LT(done, 8);
  EXPECT_FALSE(fs::exists(dir_ / "run" / "summary.csv"));
  // without --resume the directory is refused; with it the run completes
  EXPECT_EQ(run(cat(args, {"--out", "run"}), dir_).status, 2);
  const Result r = run(cat(args, {"--out", "run", "--resume"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
  EXPECT_EQ(count_tmp(dir_ / "run"), 0);
  // resuming a complete run does nothing and changes nothing
  EXPECT_EQ(run(cat(args, {"--out", "run", "--resume"}), dir_).status, 0);
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

TEST_F(VpfsimE2E, SigtermStopsTheWorkersAndTellsHowToResume) {
  const auto args = cat(kShort, {"--seeds", "0:8", "--jobs", "2", "--no-trajectories"});
  ASSERT_EQ(run(cat(args, {"--out", "ref", "--quiet"}), dir_).status, 0);
  const Proc p = spawn(cat(args, {"--out", "run"}), dir_, {{"VPFSIM_TEST_SEED_DELAY_MS", "400"}});
  const fs::path seeds = dir_ / "run" / "seeds";
  wait_for_records(seeds, 1);
  ASSERT_EQ(::kill(p.pid, SIGTERM), 0);  // only the parent: it must stop its workers itself
  const Result r = wait_for(p);
  EXPECT_EQ(r.status, 128 + SIGTERM) << r.err;
  EXPECT_NE(r.err.find("interrupted by SIGTERM"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("continue with: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  EXPECT_NE(slurp(dir_ / "run" / "manifest.json").find("\"status\": \"interrupted\""),
            std::string::npos);
  const int done = count_files(seeds, ".csv");
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  EXPECT_EQ(count_files(seeds, ".csv"), done);  // the workers are gone
  EXPECT_FALSE(fs::exists(dir_ / "run" / "summary.csv"));
  EXPECT_EQ(count_tmp(dir_ / "run"), 0);
  const Result again = run(cat(args, {"--out", "run", "--resume", "--quiet"}), dir_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

// VPFSIM_KILL_SEEDS / VPFSIM_KILL_ROUNDS enlarge it (the `full` mode: 200 seeds, 20 kills)
int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atoi(v) : fallback;
}

TEST_F(VpfsimE2E, RepeatedKillsAtRandomMomentsThenResume) {
  const int seeds = env_int("VPFSIM_KILL_SEEDS", 10);
  const int rounds = env_int("VPFSIM_KILL_ROUNDS", 6);
  const auto args =
      cat(kShort, {"--seeds", "0:" + std::to_string(seeds), "--jobs", "2", "--quiet"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> delay_ms(5, 60 * seeds);
  for (int round = 0; round < rounds; ++round) {
    const Proc p = spawn(cat(args, {"--out", "run", "--resume"}), dir_);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ::kill(p.pid, SIGKILL);
    const Result r = wait_for(p);
    EXPECT_TRUE(r.status == 128 + SIGKILL || r.status == 0) << r.status << r.err;
    // whatever is there is either complete or absent: never a summary of a partial run
    if (fs::exists(dir_ / "run" / "summary.csv")) {
      EXPECT_EQ(slurp(dir_ / "run" / "summary.csv"), slurp(dir_ / "ref" / "summary.csv"));
    }
  }
  const Result r = run(cat(args, {"--out", "run", "--resume"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
  EXPECT_EQ(count_tmp(dir_ / "run"), 0);
}

// A kill while the first seed's picture was being drawn left its temporary file in pictures/,
// and --resume kept it (found by the test above, 1 run in about 20 on a loaded machine): the
// run directory then held a file no complete run has.
TEST_F(VpfsimE2E, ResumeRemovesAPictureKilledWhileBeingDrawn) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--jobs", "2", "--quiet"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  const Proc p = spawn(cat(args, {"--out", "run"}), dir_, {{"VPFSIM_TEST_SEED_DELAY_MS", "400"}});
  const fs::path seeds = dir_ / "run" / "seeds";
  wait_for_records(seeds, 1);
  ASSERT_EQ(::kill(p.pid, SIGKILL), 0);
  EXPECT_EQ(wait_for(p).status, 128 + SIGKILL);
  fs::create_directories(dir_ / "run" / "pictures");
  const fs::path stale = dir_ / "run" / "pictures" / "seed_000000.svg.tmp.4194303.1";
  std::ofstream(stale) << "<svg";
  ASSERT_TRUE(fs::exists(stale));
  const Result r = run(cat(args, {"--out", "run", "--resume"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(count_tmp(dir_ / "run"), 0);
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

TEST_F(VpfsimE2E, TwoRunsNeverShareADirectory) {
  const auto args = cat(kShort, {"--seeds", "0:2", "--quiet", "--no-trajectories", "--out", "run"});
  ASSERT_EQ(run(args, dir_).status, 0);
  EXPECT_FALSE(fs::exists(dir_ / "run" / ".lock"));  // a finished run leaves no lock behind
  const auto before = outputs(dir_ / "run");
  // another vpfsim holds the directory (its lock)
  const int fd = ::open((dir_ / "run" / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const Result r = run(cat(args, {"--resume"}), dir_);
  ::close(fd);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("in use by another vpfsim"), std::string::npos) << r.err;
  EXPECT_EQ(outputs(dir_ / "run"), before);
}

// Two runs started at the same moment on one new --out: the directory is checked only once its
// lock is held, so one of them runs and the other is refused (before, both found it empty, and
// the second ran inside the first one's finished directory, replacing its results; issue #16).
TEST_F(VpfsimE2E, TwoFreshRunsOnOneNewDirectoryNeverBothRun) {
  const auto args = cat(kShort, {"--seeds", "0:2", "--quiet", "--no-trajectories"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  for (int round = 0; round < 5; ++round) {
    const std::string out = "run" + std::to_string(round);
    const Proc a = spawn(cat(args, {"--out", out}), dir_);
    const Proc b = spawn(cat(args, {"--out", out}), dir_);
    const Result ra = wait_for(a);
    const Result rb = wait_for(b);
    EXPECT_EQ((ra.status == 0 ? 1 : 0) + (rb.status == 0 ? 1 : 0), 1)
        << ra.status << " " << ra.err << "\n"
        << rb.status << " " << rb.err;
    const Result& refused = ra.status == 0 ? rb : ra;
    EXPECT_EQ(refused.status, 2) << refused.err;
    EXPECT_TRUE(refused.err.find("exists and is not empty") != std::string::npos ||
                refused.err.find("in use by another vpfsim") != std::string::npos)
        << refused.err;
    EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / out));
  }
}

// The red-team reproduction: files of the user's in folders named like ours survive
// --overwrite; a directory whose manifest is not vpfsim's is refused outright.
TEST_F(VpfsimE2E, OverwriteDeletesOnlyWhatVpfsimWrote) {
  const fs::path p = dir_ / "p";
  fs::create_directories(p / "seeds");
  fs::create_directories(p / "trajectories");
  fs::create_directories(p / "pictures");
  std::ofstream(p / "seeds" / "mine.txt") << "42";
  std::ofstream(p / "trajectories" / "gps.csv") << "x";
  const auto args = cat(kShort, {"--seeds", "0:3", "-q", "--out", "p", "--overwrite"});
  const Result refused = run(args, dir_);
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("no vpfsim manifest.json"), std::string::npos) << refused.err;
  std::ofstream(p / "manifest.json") << "{\"format\": \"my-gps-logger\", \"identity\": {}}";
  EXPECT_EQ(run(args, dir_).status, 2);
  EXPECT_EQ(slurp(p / "seeds" / "mine.txt"), "42");
  EXPECT_EQ(slurp(p / "trajectories" / "gps.csv"), "x");
  EXPECT_FALSE(fs::exists(p / ".lock"));
  // over a real run of ours, with the user's files added afterwards
  const fs::path q = dir_ / "q";
  ASSERT_EQ(run(cat(kShort, {"--seeds", "0:3", "-q", "--out", "q"}), dir_).status, 0);
  std::ofstream(q / "seeds" / "mine.txt") << "42";
  std::ofstream(q / "trajectories" / "gps.csv") << "x";
  const Result r = run(cat(kShort, {"--seeds", "1:2", "-q", "--out", "q", "--overwrite"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(q / "seeds" / "mine.txt"), "42");
  EXPECT_EQ(slurp(q / "trajectories" / "gps.csv"), "x");
  EXPECT_FALSE(fs::exists(q / "trajectories" / "seed_000000.csv"));
  EXPECT_TRUE(fs::exists(q / "trajectories" / "seed_000001.csv"));
}

// 20,000 robots need about 671 MB per seed (4.8 GB before issue #21's workspace): under
// `ulimit -v 500000` that is refused before the run, with the estimate, instead of bad_alloc in
// the worker and a `crashed` seed (issue #16).
TEST_F(VpfsimE2E, ARunThatCannotFitInMemoryIsRefusedBeforeItStarts) {
#ifdef VPF_SANITIZED
  GTEST_SKIP() << "ASan and TSan reserve terabytes of shadow memory: no RLIMIT_AS admits them";
#endif
  std::ostringstream toml;
  toml << "description = \"big\"\n[run]\ncontrol_period = 0.1\nseeds = [0, 1]\n[world]\nmin = [0, "
          "0]\n"
          "max = [600, 600]\n[termination]\nt_max = 2\n";
  for (int i = 0; i < 20000; ++i) {
    const double x = 5 + 4.0 * (i % 145);
    const double y = 5 + 4.0 * (i / 145);
    toml << "[[robots]]\nname = \"R" << i << "\"\nrole = \"single\"\nstart = { x = " << x
         << ", y = " << y << ", theta_deg = 0 }\ngoal = [" << x + 1 << ", " << y << "]\n";
  }
  std::ofstream(dir_ / "big.toml") << toml.str();
  const Result r = wait_for(spawn({"--scenario", "big.toml", "--seeds", "0", "--out", "big"}, dir_,
                                  {}, RLIM_INFINITY, 500'000'000ULL));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("needs about 6"), std::string::npos) << r.err;  // 671 MB
  EXPECT_NE(r.err.find(" MB of memory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ulimit -v"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "big"));
}

TEST_F(VpfsimE2E, OverwriteReplacesTheOldRun) {
  const auto args = cat(kShort, {"--quiet", "--no-trajectories"});
  ASSERT_EQ(run(cat(args, {"--seeds", "0:4", "--out", "run"}), dir_).status, 0);
  ASSERT_EQ(run(cat(args, {"--seeds", "2:4", "--out", "ref"}), dir_).status, 0);
  const Result r = run(cat(args, {"--seeds", "2:4", "--out", "run", "--overwrite"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));  // no leftovers of seeds 0 and 1
}

TEST_F(VpfsimE2E, ResumeBeforeAnySummaryOrManifestExisted) {
  const auto args = cat(kShort, {"--seeds", "0:3", "--quiet"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  // what a kill right after the first seed leaves: one record, stale temporaries, no manifest
  const fs::path d = dir_ / "run";
  fs::create_directories(d / "seeds");
  fs::create_directories(d / "trajectories");
  fs::copy_file(dir_ / "ref" / "seeds" / "seed_000001.csv", d / "seeds" / "seed_000001.csv");
  fs::copy_file(dir_ / "ref" / "trajectories" / "seed_000001.csv",
                d / "trajectories" / "seed_000001.csv");
  std::ofstream(d / "trajectories" / "seed_000002.csv.tmp.4242.0") << "time_s,robot\n0,";
  std::ofstream(d / "seeds" / "seed_000000.csv.tmp.4242.1") << "# vpfsim seed record v1";
  std::ofstream(d / "trajectories" / "seed_000000.csv") << "truncated";  // no record: redone
  const Result r = run(cat(args, {"--out", "run", "--resume"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", d));
  EXPECT_EQ(count_tmp(d), 0);
}

TEST_F(VpfsimE2E, DiskFullFailsCleanlyAndResumes) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--jobs", "2", "--quiet"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  // files may not exceed 30 kB: the manifest fits, the trajectories do not (a full disk)
  const Result r = wait_for(spawn(cat(args, {"--out", "run"}), dir_, {}, 30000));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("vpfsim: error: seed "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "run" / "summary.csv"));
  EXPECT_EQ(count_tmp(dir_ / "run"), 0);  // no partial file left behind
  const Result again = run(cat(args, {"--out", "run", "--resume"}), dir_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

TEST_F(VpfsimE2E, DiskFullOnTheFinalFilesLeavesNoneAndResumes) {
  const auto args = cat(kShort, {"--seeds", "0:40", "--jobs", "2", "--quiet", "--no-trajectories"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  // a file size limit that every record, the manifest and summary.csv fit, robots.csv not:
  // the disk fills while the finished run writes its tables
  const auto manifest = fs::file_size(dir_ / "ref" / "manifest.json");
  const auto robots = fs::file_size(dir_ / "ref" / "robots.csv");
  ASSERT_LT(manifest + 1000, robots);
  ASSERT_LT(fs::file_size(dir_ / "ref" / "summary.csv"), manifest);
  const Result r = wait_for(spawn(cat(args, {"--out", "run"}), dir_, {}, (manifest + robots) / 2));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  // none of the final files replaced: no summary.csv a script could take for a finished run,
  // and the manifest still says the run is not complete
  EXPECT_FALSE(fs::exists(dir_ / "run" / "summary.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "robots.csv"));
  // the manifest says the run failed, and why (it said "running" before issue #16)
  const std::string manifest_text = slurp(dir_ / "run" / "manifest.json");
  EXPECT_NE(manifest_text.find("\"status\": \"failed\""), std::string::npos) << manifest_text;
  EXPECT_NE(manifest_text.find("File too large"), std::string::npos);
  EXPECT_NE(r.err.find("continue with --resume"), std::string::npos) << r.err;
  EXPECT_EQ(count_tmp(dir_ / "run"), 0);
  EXPECT_EQ(count_files(dir_ / "run" / "seeds", ".csv"), 40);  // the work is kept
  const Result again = run(cat(args, {"--out", "run", "--resume"}), dir_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(slurp(dir_ / "run" / "manifest.json").find("\"resumed\": 40"), std::string::npos);
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

// A worker killed from outside (the OOM killer, an operator) costs only its seed, which is
// recorded as crashed with the signal; --resume redoes it.
TEST_F(VpfsimE2E, WorkerKilledFromOutsideCostsOnlyItsSeed) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--jobs", "2"});
  ASSERT_EQ(run(cat(args, {"--out", "ref", "--quiet"}), dir_).status, 0);
  // every worker sleeps 3 s before writing its record: a window to kill one in
  const Proc p = spawn(cat(args, {"--out", "run"}), dir_, {{"VPFSIM_TEST_SEED_DELAY_MS", "3000"}});
  const fs::path children =
      "/proc/" + std::to_string(p.pid) + "/task/" + std::to_string(p.pid) + "/children";
  pid_t worker = -1;
  for (int i = 0; i < 200 && worker < 0; ++i) {
    std::istringstream in(slurp(children));
    if (!(in >> worker)) {
      worker = -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ASSERT_GT(worker, 0) << "no worker appeared";
  ASSERT_EQ(::kill(worker, SIGKILL), 0);
  const Result r = wait_for(p);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("crashed (SIGKILL)"), std::string::npos) << r.err;
  int crashed = 0;
  for (const auto& line : lines_of(slurp(dir_ / "run" / "summary.csv"))) {
    crashed += line.find(",crashed,") != std::string::npos ? 1 : 0;
    if (line.find(",crashed,") != std::string::npos) {
      EXPECT_NE(line.find("SIGKILL"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(crashed, 1);
  EXPECT_EQ(count_tmp(dir_ / "run"), 0);
  const Result again = run(cat(args, {"--out", "run", "--resume", "--quiet"}), dir_);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

TEST_F(VpfsimE2E, ResumeRefusesAnotherConfiguration) {
  const auto args = cat(kShort, {"--seeds", "0:2", "--quiet", "--no-trajectories"});
  ASSERT_EQ(run(cat(args, {"--out", "run"}), dir_).status, 0);
  const auto before = outputs(dir_ / "run");
  const std::string manifest = slurp(dir_ / "run" / "manifest.json");
  for (const auto& extra : std::vector<std::vector<std::string>>{{"--set", "controller.k_t=0.3"},
                                                                 {"--controller", "apf"},
                                                                 {"--seeds", "0:3"},
                                                                 {"--shard", "0/2"}}) {
    auto a = cat(kShort, {"--quiet", "--no-trajectories", "--out", "run", "--resume"});
    if (extra[0] != "--seeds") {
      a = cat(a, {"--seeds", "0:2"});
    }
    const Result r = run(cat(a, extra), dir_);
    EXPECT_EQ(r.status, 2) << extra[0] << ": " << r.err;
    EXPECT_NE(r.err.find("vpfsim: error: --resume"), std::string::npos) << r.err;
  }
  // trajectories on where the run had them off
  const Result t = run(cat(kShort, {"--seeds", "0:2", "--out", "run", "--resume"}), dir_);
  EXPECT_EQ(t.status, 2) << t.err;
  // said as the options read, not inverted (it printed "there: false, now: true")
  EXPECT_NE(t.err.find("(there: --no-trajectories, now: with trajectories)"), std::string::npos)
      << t.err;
  EXPECT_EQ(outputs(dir_ / "run"), before);
  EXPECT_EQ(slurp(dir_ / "run" / "manifest.json"), manifest);
}

// --resume retries a crashed seed also without trajectories (a mutant that kept the `crashed`
// row survived the suite; issue #17).
TEST_F(VpfsimE2E, ResumeWithoutTrajectoriesRetriesACrashedSeed) {
  const auto args = cat(kShort, {"--seeds", "0:3", "--quiet", "--no-trajectories"});
  ASSERT_EQ(run(cat(args, {"--out", "ref"}), dir_).status, 0);
  const Result crashed = run(cat(args, {"--out", "run"}), dir_, {{"VPFSIM_TEST_CRASH_SEED", "1"}});
  ASSERT_EQ(crashed.status, 3) << crashed.err;
  ASSERT_NE(slurp(dir_ / "run" / "summary.csv").find("\n1,crashed,"), std::string::npos);
  const Result again = run(cat(args, {"--out", "run", "--resume"}), dir_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(slurp(dir_ / "run" / "summary.csv").find(",crashed,"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "run" / "manifest.json").find("\"resumed\": 2"), std::string::npos);
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

TEST_F(VpfsimE2E, CrashingSeedCostsOnlyThatSeed) {
  const auto args = cat(kShort, {"--seeds", "0:4", "--jobs", "2"});
  ASSERT_EQ(run(cat(args, {"--out", "ref", "--quiet"}), dir_).status, 0);
  const Result r = run(cat(args, {"--out", "run"}), dir_, {{"VPFSIM_TEST_CRASH_SEED", "2"}});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("seed 2 crashed (SIGSEGV)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("crashed 1"), std::string::npos) << r.out;  // the table says so
  const auto ref = lines_of(slurp(dir_ / "ref" / "summary.csv"));
  const auto got = lines_of(slurp(dir_ / "run" / "summary.csv"));
  ASSERT_EQ(got.size(), 5U);
  for (const std::size_t i : {0U, 1U, 2U, 4U}) {
    EXPECT_EQ(got[i], ref[i]);  // header and the other seeds untouched
  }
  EXPECT_EQ(got[3], "2,crashed,,,,,,3,,,,,,SIGSEGV,,,,,");
  EXPECT_FALSE(fs::exists(dir_ / "run" / "trajectories" / "seed_000002.csv"));
  const std::string robots = slurp(dir_ / "run" / "robots.csv");
  EXPECT_NE(robots.find("\n2,0,"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "run" / "manifest.json").find("\"crash_reason\": \"SIGSEGV\""),
            std::string::npos);
  // --resume retries the crashed seed; without the hook it now completes like the reference
  const Result again = run(cat(args, {"--out", "run", "--resume", "--quiet"}), dir_);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(same_outputs(dir_ / "ref", dir_ / "run"));
}

TEST_F(VpfsimE2E, BadUsageExitsTwoAndWritesNothing) {
  // a scenario file with a syntax error and one with an unknown key
  const fs::path bad = dir_ / "bad.toml";
  std::ofstream(bad) << "name = \"x\"\n[run\n";
  const fs::path existing = dir_ / "existing";
  fs::create_directories(existing);
  std::ofstream(existing / "keep.txt") << "mine";
  // (no arguments at all print the usage: vpfsim_cli_test.cpp)
  const std::vector<std::vector<std::string>> cases = {
      {"--scenario"},
      {"--scenario", "no_such_scenario"},
      {"--scenario", bad.string()},
      {"--scenario", "narrow_passage", "--bogus"},
      {"--scenario", "narrow_passage", "--seeds", "5:5"},
      {"--scenario", "narrow_passage", "--seeds", "x"},
      {"--scenario", "narrow_passage", "--jobs", "0x"},
      {"--scenario", "narrow_passage", "--controller", "nope"},
      {"--scenario", "narrow_passage", "--set", "termination.t_maxx=3"},
      {"--scenario", "narrow_passage", "--set", "termination.t_max=-1"},
      {"--scenario", "narrow_passage", "--set", "novalue"},
      {"--scenario", "narrow_passage", "--shard", "3/3"},
      {"--scenario", "narrow_passage", "--out", "existing"},
      {"--scenario", "narrow_passage", "--out", "existing", "--overwrite"},
      {"--scenario", "narrow_passage", "--out", "existing", "--resume"},
      {"--scenario", "narrow_passage", "--out", "x", "--resume", "--overwrite"},
      {"--scenario", "narrow_passage", "--resume"},
      {"--scenario", "narrow_passage", "--overwrite"},
      {"--scenario", "narrow_passage", "--out", ""},
      {"merge", "--out", "m"},
      {"merge", "existing", "--out", "m"},
      {"slurm", "--scenario", "narrow_passage"},
      {"slurm", "--scenario", "narrow_passage", "--seeds", "0:5000", "--tasks", "1001"},
      {"list", "--scenario", "narrow_passage"},
  };
  for (const auto& c : cases) {
    std::string joined;
    for (const auto& a : c) {
      joined += a + " ";
    }
    const Result r = run(c, dir_);
    EXPECT_EQ(r.status, 2) << joined << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("vpfsim: error: ", 0), 0U) << joined << "\n" << r.err;
    std::vector<std::string> entries;
    for (const auto& e : fs::directory_iterator(dir_)) {
      entries.push_back(e.path().filename().string());
    }
    std::sort(entries.begin(), entries.end());
    EXPECT_EQ(entries, (std::vector<std::string>{"bad.toml", "existing"})) << joined;
    EXPECT_EQ(slurp(existing / "keep.txt"), "mine");
    EXPECT_EQ(std::distance(fs::directory_iterator(existing), fs::directory_iterator()), 1);
  }
  // the scenario error names the file and the position
  const Result r = run({"--scenario", bad.string()}, dir_);
  EXPECT_NE(r.err.find("bad.toml:2:"), std::string::npos) << r.err;
}

TEST_F(VpfsimE2E, ShardsAndMergeEqualTheSingleRun) {
  const auto args = cat(kShort, {"--seeds", "0:5", "--quiet"});
  ASSERT_EQ(run(cat(args, {"--out", "whole"}), dir_).status, 0);
  for (int k = 0; k < 3; ++k) {
    const Result r = run(
        cat(args, {"--shard", std::to_string(k) + "/3", "--out", "shards/" + std::to_string(k)}),
        dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(count_files(dir_ / "shards" / "1" / "seeds", ".csv"), 2);  // seeds 1 and 4
  // an incomplete set of shards is refused and writes nothing
  const Result partial = run({"merge", "shards/0", "shards/2", "--out", "partial"}, dir_);
  EXPECT_EQ(partial.status, 1) << partial.err;
  EXPECT_NE(partial.err.find("1,4"), std::string::npos) << partial.err;
  EXPECT_FALSE(fs::exists(dir_ / "partial"));
  const Result m = run({"merge", "shards/0", "shards/1", "shards/2", "--out", "merged"}, dir_);
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_NE(m.out.find("seeds          5"), std::string::npos) << m.out;
  EXPECT_TRUE(same_outputs(dir_ / "whole", dir_ / "merged"));
  // idempotent, whatever the order
  ASSERT_EQ(
      run({"merge", "shards/2", "shards/0", "shards/1", "--out", "merged", "-q"}, dir_).status, 0);
  EXPECT_TRUE(same_outputs(dir_ / "whole", dir_ / "merged"));
  // a shard of another configuration is refused
  ASSERT_EQ(
      run(cat(kShort, {"--seeds", "0:5", "--quiet", "--controller", "apf", "--out", "apf"}), dir_)
          .status,
      0);
  EXPECT_EQ(run({"merge", "shards/0", "apf", "--out", "mixed"}, dir_).status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "mixed"));
}

TEST_F(VpfsimE2E, SlurmArrayEnvironmentPicksTheShard) {
  const auto args = cat(kShort, {"--seeds", "0:6", "--quiet", "--no-trajectories"});
  const Env task = {{"SLURM_ARRAY_TASK_ID", "11"},
                    {"SLURM_ARRAY_TASK_MIN", "10"},
                    {"SLURM_ARRAY_TASK_MAX", "12"},
                    {"SLURM_ARRAY_TASK_COUNT", "3"}};
  ASSERT_EQ(run(cat(args, {"--out", "t"}), dir_, task).status, 0);
  const auto summary = lines_of(slurp(dir_ / "t" / "summary.csv"));
  ASSERT_EQ(summary.size(), 3U);  // seeds 1 and 4
  EXPECT_EQ(summary[1].rfind("1,", 0), 0U);
  EXPECT_EQ(summary[2].rfind("4,", 0), 0U);
  EXPECT_NE(slurp(dir_ / "t" / "manifest.json").find("\"shard\": \"1/3\""), std::string::npos);
  // a stepped array (--array=10-14:2) is refused
  const Env stepped = {{"SLURM_ARRAY_TASK_ID", "12"},
                       {"SLURM_ARRAY_TASK_MIN", "10"},
                       {"SLURM_ARRAY_TASK_MAX", "14"},
                       {"SLURM_ARRAY_TASK_COUNT", "3"},
                       {"SLURM_ARRAY_TASK_STEP", "2"}};
  const Result r = run(cat(args, {"--out", "s"}), dir_, stepped);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("stepped or sparse"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "s"));
}

TEST_F(VpfsimE2E, SlurmScriptIsValidBash) {
  const Result r = run({"slurm", "--scenario", "narrow_passage", "--seeds", "0:40", "--tasks", "4",
                        "--out", "campaign", "--no-trajectories"},
                       dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("#SBATCH --array=0-3\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("afterok"), std::string::npos);
  EXPECT_NE(r.out.find((dir_ / "campaign").string()), std::string::npos);  // absolute
  EXPECT_FALSE(fs::exists(dir_ / "campaign"));  // printing writes nothing
  std::ofstream(dir_ / "submit.sh") << r.out;
  const std::string check = "bash -n '" + (dir_ / "submit.sh").string() + "'";
  EXPECT_EQ(std::system(check.c_str()), 0);
}

/// Runs `bash script` in `cwd` with `env` added; its exit status.
int run_bash(const fs::path& script, const fs::path& cwd, const Env& env) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) {
      ::_exit(126);
    }
    for (const auto& [k, v] : env) {
      ::setenv(k.c_str(), v.c_str(), 1);
    }
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::execlp("bash", "bash", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// Hostile names (red team, issue #16): `$(...)`, backticks, `$`, `\`, quotes and `%` in the
// scenario path, a --set value and --out. Nothing may run on the login node at `bash submit.sh`
// or on a compute node, and every value must arrive byte for byte. sbatch is a stand-in that
// records its arguments; the batch scripts it was given are then run as Slurm would run them.
TEST_F(VpfsimE2E, SlurmScriptQuotesHostileNames) {
  const std::string evil = "a $(touch PWNED1) `touch PWNED2` $HOME \\n 'q\" %j";
  const fs::path scen_dir = dir_ / ("sc " + evil);
  fs::create_directories(scen_dir);
  std::ofstream(scen_dir / "np.toml")
      << "description = \"x\"\n[run]\ncontrol_period = 0.1\nseeds = [0, 2]\n[world]\n"
         "min = [0, 0]\nmax = [6, 4]\n[termination]\nt_max = 4\n[[robots]]\nname = \"R\"\n"
         "role = \"single\"\nstart = { x = 1, y = 2, theta_deg = 0 }\ngoal = [3, 2]\n";
  // a TOML basic string: its \\\\ is one backslash
  const std::string description = "d $(touch PWNED3) `touch PWNED4` $HOME \\\\ ' %a";
  const fs::path out = dir_ / ("out " + evil);
  const Result r = run({"slurm", "--scenario", (scen_dir / "np.toml").string(), "--seeds", "0:2",
                        "--tasks", "1", "--set", "description=\"" + description + "\"",
                        "--partition", "p $(touch PWNED5)", "--out", out.string()},
                       dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ofstream(dir_ / "submit.sh") << r.out;
  fs::create_directories(dir_ / "bin");
  std::ofstream(dir_ / "bin" / "sbatch")
      << "#!/bin/bash\nprintf '%s\\n' \"$@\" >> \"$SBATCH_LOG\"\necho 4242\n";
  fs::permissions(dir_ / "bin" / "sbatch", fs::perms::owner_all);
  const std::string path = (dir_ / "bin").string() + ":" + std::getenv("PATH");
  const fs::path log = dir_ / "sbatch.log";
  ASSERT_EQ(run_bash(dir_ / "submit.sh", dir_, {{"PATH", path}, {"SBATCH_LOG", log.string()}}), 0);
  const std::string args = slurp(log);
  EXPECT_NE(args.find("--partition=p $(touch PWNED5)\n"), std::string::npos) << args;
  // Slurm's % patterns: the directory's own % is escaped, the task index is not
  std::string pattern = out.string();
  pattern.replace(pattern.find("%j"), 2, "%%j");
  EXPECT_NE(args.find("--output=" + pattern + "/logs/shard_%a.log\n"), std::string::npos) << args;
  EXPECT_NE(args.find("--dependency=afterok:4242\n"), std::string::npos) << args;
  // the compute nodes: the array task, then the merge
  const Env task = {{"SLURM_ARRAY_TASK_ID", "0"},
                    {"SLURM_ARRAY_TASK_MIN", "0"},
                    {"SLURM_ARRAY_TASK_MAX", "0"},
                    {"SLURM_ARRAY_TASK_COUNT", "1"},
                    {"SLURM_CPUS_PER_TASK", "1"}};
  EXPECT_EQ(run_bash(out / "logs" / "shard.sbatch", dir_, task), 0);
  EXPECT_EQ(run_bash(out / "logs" / "merge.sbatch", dir_, {}), 0);
  EXPECT_EQ(lines_of(slurp(out / "summary.csv")).size(), 3U) << slurp(out / "summary.csv");
  // the --set value arrived intact (the canonical scenario text in the manifest holds it)
  const std::string manifest = slurp(out / "manifest.json");
  EXPECT_NE(manifest.find("d $(touch PWNED3) `touch PWNED4` $HOME "), std::string::npos)
      << manifest;
  EXPECT_NE(manifest.find(" ' %a"), std::string::npos) << manifest;
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    EXPECT_NE(e.path().filename().string().rfind("PWNED", 0), 0U) << "ran: " << e.path();
  }
}

// render picks the smallest seed with a trajectory by number, keeping all its digits (it took
// the string-sorted first name and 6 digits of it: seed_1000000 became seed_100000); bad
// --seed, --time and --cell values are usage errors (issue #16).
TEST_F(VpfsimE2E, RenderAndFieldTakeOnlyValidSeedsAndNumbers) {
  ASSERT_EQ(
      run(cat(kShort, {"--seeds", "999999,1000000", "-q", "--out", "r", "--no-pictures"}), dir_)
          .status,
      0);
  const Result r = run({"render", "--run", "r", "--out", "first.svg"}, dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(dir_ / "first.svg").find("999999"), std::string::npos);
  const Result big = run({"render", "--run", "r", "--seed", "1000000", "--out", "big.svg"}, dir_);
  EXPECT_EQ(big.status, 0) << big.err;
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"render", "--run", "r", "--seed", "-5", "--out", "x.svg"},
           {"render", "--run", "r", "--seed", "1e3", "--out", "x.svg"},
           {"field", "--scenario", "narrow_passage", "--time", "nan", "--out", "x.svg"},
           {"field", "--scenario", "narrow_passage", "--time", "-1", "--out", "x.svg"},
           {"field", "--scenario", "narrow_passage", "--cell", "inf", "--out", "x.svg"}}) {
    const Result b = run(bad, dir_);
    EXPECT_EQ(b.status, 2) << bad[3] << " " << bad[4] << ": " << b.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.svg"));
  }
}

// Every plain run draws its first seed (issue #7); the picture reads the run's own robots.csv, so
// a column added to it must not silently cost the pictures.
TEST_F(VpfsimE2E, PlainRunDrawsItsFirstSeed) {
  const Result r = run(cat(kShort, {"--seeds", "0:2", "--out", "run"}), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const fs::path svg = dir_ / "run" / "pictures" / "seed_000000.svg";  // the first seed
  ASSERT_TRUE(fs::exists(svg)) << svg;
  EXPECT_NE(slurp(svg).find("</svg>"), std::string::npos);
}

TEST_F(VpfsimE2E, DefaultOutputDirectoryAndLatestLink) {
  const auto args = cat(kShort, {"--seeds", "0:2", "--no-trajectories"});
  const Result a = run(args, dir_);
  ASSERT_EQ(a.status, 0) << a.err;
  for (const char* s : {"seeds ", "success rate", "outcomes", "time (success)", "min clearance",
                        "collisions", "wall time", "runs/narrow_passage/"}) {
    EXPECT_NE(a.out.find(s), std::string::npos) << s << "\n" << a.out;
  }
  const fs::path latest = dir_ / "runs" / "narrow_passage" / "latest";
  ASSERT_TRUE(fs::is_symlink(latest));
  const fs::path first = fs::read_symlink(latest);
  EXPECT_TRUE(first.is_relative());
  EXPECT_TRUE(fs::exists(latest / "summary.csv"));
  const Result b = run(args, dir_);  // a second run gets its own directory
  ASSERT_EQ(b.status, 0) << b.err;
  const fs::path second = fs::read_symlink(latest);
  EXPECT_NE(first, second);
  EXPECT_EQ(slurp(dir_ / "runs" / "narrow_passage" / first / "summary.csv"),
            slurp(latest / "summary.csv"));
}

}  // namespace
}  // namespace vpf

namespace vpf {
namespace {

// issue #10: every file of the bad-input catalogue, run through vpfsim itself: exit 2, the
// message names file:line:col and the key (tests/bad_inputs/expected.txt), no crash, and no
// output directory is created
TEST(VpfsimBadInputs, CatalogueExitsTwoWithLocationAndWritesNothing) {
  const fs::path dir = fs::path(VPF_SOURCE_DIR) / "tests" / "bad_inputs";
  std::ifstream expected(dir / "expected.txt");
  ASSERT_TRUE(expected) << "missing expected.txt";
  std::string line;
  int checked = 0;
  while (std::getline(expected, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    const std::string file = line.substr(0, tab);
    const std::string want = line.substr(tab + 1);
    const fs::path cwd = fresh_dir("bad_" + file);
    const fs::path path = dir / file;
    const Result r = run({"--scenario", path.string(), "--seeds", "0:2", "--out", "out"}, cwd);
    EXPECT_EQ(r.status, 2) << file << "\n" << r.err;
    EXPECT_NE(r.err.find(path.string() + want), std::string::npos)
        << file << ": expected '" << want << "' after the path in:\n"
        << r.err;
    EXPECT_EQ(r.err.rfind("vpfsim: error: ", 0), 0u) << file << "\n" << r.err;
    EXPECT_FALSE(fs::exists(cwd / "out")) << file << ": an output directory was created";
    EXPECT_FALSE(fs::exists(cwd / "runs")) << file << ": a runs/ directory was created";
    fs::remove_all(cwd);
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

}  // namespace
}  // namespace vpf
