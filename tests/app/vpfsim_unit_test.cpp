// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Unit tests of vpfsim's own logic (seed specs, shards, CSV, atomic files, records, manifest
// JSON, the process pool with a fake simulator). No real simulation here.

#include <clocale>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <locale>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/scenario.hpp>

#include "compare.hpp"
#include "csv.hpp"
#include "fsutil.hpp"
#include "json.hpp"
#include "merge.hpp"
#include "records.hpp"
#include "report.hpp"
#include "resources.hpp"
#include "runner.hpp"
#include "seeds.hpp"
#include "slurm.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace vpf {
namespace {

namespace fs = std::filesystem;
using vpfsim::Shard;
using Seeds = std::vector<std::uint64_t>;

fs::path fresh_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("vpfsim_unit_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  return vpfsim::read_file(p).value_or("<missing>");
}

// ---- seed specifications
// -------------------------------------------------------------------------

TEST(SeedSpecTest, HalfOpenRangeSingleAndList) {
  EXPECT_EQ(vpfsim::parse_seed_spec("0:5"), (Seeds{0, 1, 2, 3, 4}));
  EXPECT_EQ(vpfsim::parse_seed_spec("7"), (Seeds{7}));
  EXPECT_EQ(vpfsim::parse_seed_spec("1,5,9"), (Seeds{1, 5, 9}));
  EXPECT_EQ(vpfsim::parse_seed_spec("9,1,5"), (Seeds{1, 5, 9}));
  EXPECT_EQ(vpfsim::parse_seed_spec(" 3:5 , 10 "), (Seeds{3, 4, 10}));
  EXPECT_EQ(vpfsim::parse_seed_spec("0:3,2:4,2"), (Seeds{0, 1, 2, 3}));  // deduplicated
  EXPECT_EQ(vpfsim::parse_seed_spec("18446744073709551614:18446744073709551615"),
            (Seeds{18446744073709551614ULL}));
}

TEST(SeedSpecTest, RejectsBadSpecsWithTheSpecInTheMessage) {
  for (const char* bad : {"", " ", "5:5", "5:2", "a", "1,,2", "1,", ",1", "-1", "1:", ":3", "1:2:3",
                          "+4", "1.5", "0x10", "18446744073709551616", "0:100000000"}) {
    try {
      (void)vpfsim::parse_seed_spec(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const vpfsim::UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--seeds"), std::string::npos) << e.what();
    }
  }
}

// the loader holds a scenario's default seed range to the limit of --seeds (issue #16)
static_assert(vpf::sim::kMaxSeedsPerRun == vpfsim::kMaxSeeds);

TEST(SeedSpecTest, CompactFormatRoundTrips) {
  const Seeds s{0, 1, 2, 3, 7, 9, 10, 11, 100};
  EXPECT_EQ(vpfsim::format_seed_list(s), "0:4,7,9:12,100");
  EXPECT_EQ(vpfsim::parse_seed_spec(vpfsim::format_seed_list(s)), s);
  EXPECT_EQ(vpfsim::format_seed_list({}), "");
}

// ---- shards
// ---------------------------------------------------------------------------------------

TEST(ShardTest, ParsesKOverN) {
  const Shard s = vpfsim::parse_shard("2/5");
  EXPECT_EQ(s.index, 2U);
  EXPECT_EQ(s.count, 5U);
  for (const char* bad : {"5/5", "1/0", "1", "a/b", "-1/3", "1/3/4", "/3"}) {
    EXPECT_THROW((void)vpfsim::parse_shard(bad), vpfsim::UsageError) << bad;
  }
}

TEST(ShardTest, ShardsPartitionTheSeedsStrided) {
  const Seeds all = vpfsim::parse_seed_spec("0:10,20,33:36");
  for (std::uint64_t n = 1; n <= 15; ++n) {
    Seeds joined;
    for (std::uint64_t k = 0; k < n; ++k) {
      const Seeds part = vpfsim::shard_seeds(all, {k, n});
      // strided: positions k, k+n, ...
      for (std::size_t i = 0; i < part.size(); ++i) {
        EXPECT_EQ(part[i], all[static_cast<std::size_t>(k) + i * static_cast<std::size_t>(n)]);
      }
      // balanced within one seed
      EXPECT_LE(part.size(), all.size() / n + 1);
      EXPECT_GE(part.size(), all.size() / n);
      joined.insert(joined.end(), part.begin(), part.end());
    }
    std::sort(joined.begin(), joined.end());
    EXPECT_EQ(joined, all) << "n=" << n;  // disjoint and complete
  }
  EXPECT_EQ(vpfsim::shard_seeds(all, {1, 4}), (Seeds{1, 5, 9, 35}));
}

TEST(ShardTest, SlurmArrayDefaults) {
  std::map<std::string, std::string> env;
  const vpfsim::EnvFn get = [&](const char* k) -> const char* {
    const auto it = env.find(k);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_FALSE(vpfsim::shard_from_slurm(get).has_value());  // not in an array
  env = {{"SLURM_ARRAY_TASK_ID", "12"},
         {"SLURM_ARRAY_TASK_MIN", "10"},
         {"SLURM_ARRAY_TASK_MAX", "13"},
         {"SLURM_ARRAY_TASK_COUNT", "4"},
         {"SLURM_ARRAY_TASK_STEP", "1"}};
  const auto s = vpfsim::shard_from_slurm(get);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->index, 2U);
  EXPECT_EQ(s->count, 4U);
  // stepped (--array=1-7:2): MAX-MIN+1 = 7 != COUNT = 4
  env = {{"SLURM_ARRAY_TASK_ID", "3"},
         {"SLURM_ARRAY_TASK_MIN", "1"},
         {"SLURM_ARRAY_TASK_MAX", "7"},
         {"SLURM_ARRAY_TASK_COUNT", "4"}};
  EXPECT_THROW((void)vpfsim::shard_from_slurm(get), vpfsim::UsageError);
  // sparse (--array=0,5): COUNT 2, MIN 0, MAX 5
  env = {{"SLURM_ARRAY_TASK_ID", "5"},
         {"SLURM_ARRAY_TASK_MIN", "0"},
         {"SLURM_ARRAY_TASK_MAX", "5"},
         {"SLURM_ARRAY_TASK_COUNT", "2"}};
  EXPECT_THROW((void)vpfsim::shard_from_slurm(get), vpfsim::UsageError);
  // a step other than 1 even when the count happens to fit
  env = {{"SLURM_ARRAY_TASK_ID", "0"},
         {"SLURM_ARRAY_TASK_MIN", "0"},
         {"SLURM_ARRAY_TASK_MAX", "0"},
         {"SLURM_ARRAY_TASK_COUNT", "1"},
         {"SLURM_ARRAY_TASK_STEP", "3"}};
  EXPECT_THROW((void)vpfsim::shard_from_slurm(get), vpfsim::UsageError);
  // incomplete environment
  env = {{"SLURM_ARRAY_TASK_ID", "0"}};
  EXPECT_THROW((void)vpfsim::shard_from_slurm(get), vpfsim::UsageError);
}

TEST(SeedFileNameTest, SixDigitsAndExactInverse) {
  EXPECT_EQ(vpfsim::seed_stem(0), "seed_000000");
  EXPECT_EQ(vpfsim::seed_stem(123), "seed_000123");
  EXPECT_EQ(vpfsim::seed_stem(1234567), "seed_1234567");
  EXPECT_EQ(vpfsim::parse_seed_file_name("seed_000123.csv", ".csv"), 123U);
  EXPECT_EQ(vpfsim::parse_seed_file_name("seed_1234567.csv", ".csv"), 1234567U);
  EXPECT_FALSE(vpfsim::parse_seed_file_name("seed_123.csv", ".csv"));  // not canonical
  EXPECT_FALSE(vpfsim::parse_seed_file_name("seed_000123.json", ".csv"));
  EXPECT_FALSE(vpfsim::parse_seed_file_name("seed_00012x.csv", ".csv"));
}

// ---- CSV
// ------------------------------------------------------------------------------------------

// --trajectory-period S in control ticks (issue #21): positive whole multiples only
TEST(TrajectoryPeriodTest, WholeMultiplesOfTheControlPeriodOnly) {
  EXPECT_EQ(vpfsim::trajectory_period_ticks("", 0.1), 1);
  EXPECT_EQ(vpfsim::trajectory_period_ticks("0.1", 0.1), 1);
  EXPECT_EQ(vpfsim::trajectory_period_ticks("0.3", 0.1), 3);  // 2.9999999999999996 ticks in doubles
  EXPECT_EQ(vpfsim::trajectory_period_ticks("0.7", 0.1), 7);
  EXPECT_EQ(vpfsim::trajectory_period_ticks("1", 0.1), 10);
  EXPECT_EQ(vpfsim::trajectory_period_ticks("1e1", 0.05), 200);
  EXPECT_EQ(vpfsim::trajectory_period_ticks("0.02", 0.02), 1);
  for (const char* bad : {"0", "-1", "0.25", "0.05", "0.1000001", "abc", "1s", "inf", "nan"}) {
    try {
      (void)vpfsim::trajectory_period_ticks(bad, 0.1);
      ADD_FAILURE() << bad << " accepted";
    } catch (const vpfsim::UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--trajectory-period ") + bad),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("control_period is 0.1 s"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(vpfsim::parse_compression(""), vpfsim::TrajectoryCompression::kNone);
  EXPECT_EQ(vpfsim::parse_compression("none"), vpfsim::TrajectoryCompression::kNone);
  EXPECT_EQ(vpfsim::parse_compression("zstd"), vpfsim::TrajectoryCompression::kZstd);
  EXPECT_THROW((void)vpfsim::parse_compression("gzip"), vpfsim::UsageError);
  EXPECT_EQ(vpfsim::RunPaths("d", vpfsim::TrajectoryCompression::kZstd).trajectory(7),
            fs::path("d/trajectories/seed_000007.csv.zst"));
  EXPECT_EQ(vpfsim::RunPaths("d").trajectory(7), fs::path("d/trajectories/seed_000007.csv"));
}

TEST(CsvTest, DoublesRoundTripExactly) {
  std::mt19937_64 rng(7);
  std::vector<double> xs{0.0,
                         -0.0,
                         0.1,
                         1.0 / 3.0,
                         20.700000000000003,
                         1e-300,
                         std::numeric_limits<double>::denorm_min(),
                         std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::lowest()};
  for (int i = 0; i < 2000; ++i) {
    std::uint64_t bits = rng();
    double x = 0;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) {
      xs.push_back(x);
    }
  }
  for (const double x : xs) {
    const std::string s = vpfsim::format_double(x);
    const auto back = vpfsim::parse_double(s);
    ASSERT_TRUE(back.has_value()) << s;
    std::uint64_t a = 0, b = 0;
    std::memcpy(&a, &*back, sizeof a);
    std::memcpy(&b, &x, sizeof b);
    EXPECT_EQ(a, b) << s;                       // bit for bit (also the sign of zero)
    EXPECT_EQ(s.find(','), std::string::npos);  // never a decimal comma
  }
  EXPECT_EQ(vpfsim::format_double(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(vpfsim::format_double(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(vpfsim::format_double(std::nan("")), "nan");
  EXPECT_EQ(vpfsim::format_double(0.5), "0.5");
  EXPECT_EQ(vpfsim::format_double(200.0), "200");
}

TEST(CsvTest, FormattingIgnoresTheLocale) {
  // a global C++ locale with a decimal comma (and the C locale too, where one is installed)
  struct CommaPunct : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
  };

  const std::locale saved;
  std::locale::global(std::locale(std::locale::classic(), new CommaPunct));
  const bool c_locale = std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr;
  std::ostringstream probe;
  probe << 0.25;
  EXPECT_EQ(probe.str(), "0,25");  // the locale is really active
  EXPECT_EQ(vpfsim::format_double(0.25), "0.25");
  EXPECT_EQ(vpfsim::parse_double("0.25"), 0.25);
  EXPECT_FALSE(vpfsim::parse_double("0,25").has_value());
  if (c_locale) {
    std::setlocale(LC_NUMERIC, "C");
  }
  std::locale::global(saved);
}

TEST(CsvTest, FieldsQuoteAndSplitBack) {
  const std::vector<std::string> fields{"plain", "", "a,b", "say \"hi\"", "x\ny", "\"", ",,"};
  vpfsim::CsvRow row;
  for (const auto& f : fields) {
    row.str(f);
  }
  EXPECT_EQ(vpfsim::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(vpfsim::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  const auto back = vpfsim::split_csv_line(row.line());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, fields);
  EXPECT_FALSE(vpfsim::split_csv_line("\"open"));
  EXPECT_FALSE(vpfsim::split_csv_line("\"a\"b,c"));
  EXPECT_FALSE(vpfsim::split_csv_line("a\"b"));
  EXPECT_EQ(vpfsim::split_csv_line(",")->size(), 2U);
}

TEST(CsvTest, SplitLinesMarksATruncatedLastLine) {
  bool terminated = false;
  auto lines = vpfsim::split_lines("a\nb\n", &terminated);
  EXPECT_EQ(lines.size(), 2U);
  EXPECT_TRUE(terminated);
  lines = vpfsim::split_lines("a\nb", &terminated);
  EXPECT_EQ(lines.size(), 2U);
  EXPECT_FALSE(terminated);
}

// ---- atomic files
// ---------------------------------------------------------------------------------

TEST(AtomicWriteTest, WritesReplacesAndLeavesNoTemporaries) {
  const fs::path d = fresh_dir("atomic");
  const fs::path f = d / "summary.csv";
  vpfsim::atomic_write(f, "one\n");
  EXPECT_EQ(slurp(f), "one\n");
  vpfsim::atomic_write(f, std::string(1 << 20, 'x'));
  EXPECT_EQ(fs::file_size(f), 1U << 20);
  vpfsim::atomic_write(f, "");
  EXPECT_EQ(slurp(f), "");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    EXPECT_FALSE(vpfsim::is_tmp_name(e.path().filename().string())) << e.path();
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  fs::remove_all(d);
}

TEST(AtomicWriteTest, FailureKeepsTheOldFileAndThrows) {
  const fs::path d = fresh_dir("atomic_fail");
  EXPECT_THROW(vpfsim::atomic_write(d / "no_such_dir" / "f.csv", "x"), vpfsim::IoError);
  // a file-size limit makes the write fail midway (disk full stand-in), in a child process
  const fs::path f = d / "robots.csv";
  vpfsim::atomic_write(f, "old\n");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);

    struct rlimit rl {};

    rl.rlim_cur = rl.rlim_max = 1000;
    ::setrlimit(RLIMIT_FSIZE, &rl);
    try {
      vpfsim::atomic_write(f, std::string(100000, 'y'));
    } catch (const vpfsim::IoError&) {
      ::_exit(42);
    }
    ::_exit(0);
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 42);
  EXPECT_EQ(slurp(f), "old\n");
  EXPECT_EQ(vpfsim::remove_tmp_files(d), 0);  // the failed temp was cleaned up by the writer
  fs::remove_all(d);
}

TEST(AtomicWriteTest, BufferedPiecesAppearWholeOnlyOnCommit) {
  const fs::path d = fresh_dir("atomic_pieces");
  const fs::path f = d / "summary.csv";
  std::string want;
  {
    vpfsim::AtomicFile a(f);
    // small pieces across many buffer fills, and one piece larger than the buffer
    for (int i = 0; i < 20000; ++i) {
      const std::string piece = std::to_string(i) + ",row\n";
      a.write(piece);
      want += piece;
      if (i == 7777) {
        const std::string big(vpfsim::AtomicFile::kBuffer + 3, 'b');
        a.write(big);
        want += big;
      }
    }
    EXPECT_FALSE(fs::exists(f));  // nothing under the final name before commit()
    a.commit();
  }
  EXPECT_EQ(slurp(f), want);
  {
    vpfsim::AtomicFile dropped(d / "robots.csv");
    dropped.write(std::string(3 * vpfsim::AtomicFile::kBuffer, 'x'));
  }
  EXPECT_FALSE(fs::exists(d / "robots.csv"));
  EXPECT_EQ(vpfsim::remove_tmp_files(d), 0);
  fs::remove_all(d);
}

TEST(AtomicWriteTest, StaleTemporariesAreRemovedSelectively) {
  const fs::path d = fresh_dir("stale");
  vpfsim::atomic_write(d / "seed_000001.csv", "done");
  vpfsim::atomic_write(d / "seed_000002.csv.tmp.111.0", "partial");
  vpfsim::atomic_write(d / "seed_000003.csv.tmp.222.5", "partial");
  EXPECT_EQ(vpfsim::remove_tmp_files(d, 111), 1);
  EXPECT_TRUE(fs::exists(d / "seed_000003.csv.tmp.222.5"));
  EXPECT_EQ(vpfsim::remove_tmp_files(d), 1);
  EXPECT_EQ(vpfsim::list_names(d, "seed_", ".csv"), (std::vector<std::string>{"seed_000001.csv"}));
  fs::remove_all(d);
}

TEST(DirLockTest, SecondHolderIsRefused) {
  const fs::path d = fresh_dir("lock");
  vpfsim::DirLock a;
  vpfsim::DirLock b;
  std::string holder;
  ASSERT_TRUE(a.acquire(d, holder));
  EXPECT_FALSE(b.acquire(d, holder));
  EXPECT_EQ(holder, std::to_string(::getpid()));
  fs::remove_all(d);
}

// ---- records
// --------------------------------------------------------------------------------------

sim::SeedResult fake_result(std::uint64_t seed) {
  sim::SeedResult r;
  r.seed = seed;
  r.outcome = seed % 3 == 0 ? "success" : "stuck";
  r.time_s = 10.0 + static_cast<double>(seed) * 0.1;
  r.collisions = static_cast<int>(seed % 2);
  r.min_clearance_m = 1.0 / static_cast<double>(seed + 3);
  r.path_length_m = 3.3;
  r.pallets_delivered = 1;
  for (int i = 0; i < 2; ++i) {
    sim::RobotResult rb;
    rb.robot = i;
    rb.name = i == 0 ? "L" : "F,1";  // a name that needs quoting
    rb.role = i == 0 ? "leader" : "follower";
    rb.outcome = i == 0 ? "success" : r.outcome;
    rb.time_s = r.time_s;
    rb.min_clearance_static_m = std::numeric_limits<double>::infinity();
    r.robots.push_back(rb);
  }
  for (int k = 0; k < 3; ++k) {
    sim::TrajectorySample s;
    s.time_s = 0.1 * k;
    s.robot = k % 2;
    s.x_m = static_cast<double>(seed) + 0.5 * k;
    s.mode = "free";
    s.status = "ok";
    s.seed = seed;
    s.name = k % 2 == 0 ? "L" : "F,1";
    s.tick = k;
    r.trajectory.push_back(s);
  }
  return r;
}

TEST(RecordTest, TimesInWholeTicksPrintAsTheTickCount) {
  sim::SeedResult r = fake_result(0);
  r.time_s = 229 * 0.1;  // 22.900000000000002
  r.waiting_time_s = 37 * 0.1;
  r.robots[0].time_s = 229 * 0.1;
  r.robots[0].waiting_time_s = 37 * 0.1;
  r.robots[0].longest_still_s = 27.5 - 26.6;  // a difference of two tick times
  const auto rec = vpfsim::parse_record(vpfsim::make_record({"h", "", ""}, r, 0.1));
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->summary_line.rfind("0,success,22.9,", 0), 0U) << rec->summary_line;
  EXPECT_NE(rec->summary_line.find(",3.7,"), std::string::npos) << rec->summary_line;
  EXPECT_EQ(rec->robot_lines[0].rfind("0,0,L,leader,success,22.9,", 0), 0U) << rec->robot_lines[0];
  EXPECT_NE(rec->robot_lines[0].find(",3.7,0,0.9"), std::string::npos) << rec->robot_lines[0];
  EXPECT_EQ(rec->time_s, 22.9);
  // without a period, as they are
  const auto raw = vpfsim::parse_record(vpfsim::make_record({"h", "", ""}, r));
  ASSERT_TRUE(raw.has_value());
  EXPECT_EQ(raw->summary_line.rfind("0,success,22.900000000000002,", 0), 0U) << raw->summary_line;
}

TEST(RecordTest, RoundTripsAndHasExactHeaders) {
  const std::string rec_text = vpfsim::make_record(
      {"fnv1a64:0123456789abcdef", "sha256:exe", "sha256:traj"}, fake_result(42));
  const auto rec = vpfsim::parse_record(rec_text);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->seed, 42U);
  EXPECT_EQ(rec->hash, "fnv1a64:0123456789abcdef");
  EXPECT_EQ(rec->executable_sha256, "sha256:exe");
  EXPECT_EQ(rec->trajectory_sha256, "sha256:traj");
  EXPECT_EQ(rec->outcome, "success");
  EXPECT_EQ(rec->robot_lines.size(), 2U);
  EXPECT_EQ(rec->time_s, 10.0 + 42 * 0.1);
  EXPECT_EQ(rec->min_clearance_m, 1.0 / 45.0);
  EXPECT_FALSE(rec->crashed());
  EXPECT_EQ(rec->summary_line.rfind("42,success,", 0), 0U);
  EXPECT_NE(rec->robot_lines[1].find("\"F,1\""), std::string::npos);
  EXPECT_NE(rec->robot_lines[0].find(",inf,"), std::string::npos);
  // a leader has no slot: its formation columns are empty, not 0; a follower's are numbers
  EXPECT_NE(rec->robot_lines[0].find(",0,,,,,0,"), std::string::npos) << rec->robot_lines[0];
  EXPECT_NE(rec->robot_lines[1].find(",0,0,0,0,0,0,"), std::string::npos) << rec->robot_lines[1];
  // robots_delivered_fraction: both robots succeeded; deliveries_per_hour: 1 pallet in 14.2 s
  const auto fields = *vpfsim::split_csv_line(rec->summary_line);
  ASSERT_EQ(fields.size(), vpfsim::kSummaryColumns);
  EXPECT_EQ(fields[17], "1");
  EXPECT_DOUBLE_EQ(std::stod(fields[18]), 3600.0 / 14.2);
  EXPECT_EQ(rec->robots, 2);
  EXPECT_EQ(rec->robots_succeeded, 2);
  const auto half = vpfsim::parse_record(vpfsim::make_record({"h", "", ""}, fake_result(1)));
  ASSERT_TRUE(half.has_value());
  EXPECT_EQ((*vpfsim::split_csv_line(half->summary_line))[17], "0.5");
  // the headers are the public contract
  EXPECT_EQ(
      std::string(vpfsim::kSummaryHeader)
          .rfind("seed,outcome,time_s,collisions,min_clearance_m,path_length_m,pallets_delivered,"
                 "robots,robots_succeeded,",
                 0),
      0U);
  EXPECT_EQ(vpfsim::split_csv_line(vpfsim::kSummaryHeader)->size(), vpfsim::kSummaryColumns);
  EXPECT_EQ(vpfsim::split_csv_line(vpfsim::kRobotsHeader)->size(), vpfsim::kRobotsColumns);
  EXPECT_EQ(std::string(vpfsim::kTrajectoryHeader),
            "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
            "formation_error_m,formation_error_rad,target,seed,name,tick");
  EXPECT_EQ(std::string(vpfsim::kSummaryHeader)
                .substr(vpfsim::kSummaryHeader.rfind(",robots_blocked,") + 1),
            "robots_blocked,robots_circulation_failed,robots_delivered_fraction,"
            "deliveries_per_hour");
}

TEST(RecordTest, EveryTruncationIsRejected) {
  const std::string text =
      vpfsim::make_record({"fnv1a64:0000000000000000", "sha256:e", ""}, fake_result(7));
  ASSERT_TRUE(vpfsim::parse_record(text).has_value());
  for (std::size_t n = 0; n < text.size(); ++n) {
    EXPECT_FALSE(vpfsim::parse_record(text.substr(0, n)).has_value()) << "prefix " << n;
  }
  // a missing robot row
  std::string dropped = text;
  const auto pos = dropped.find("\n7,1,");
  dropped.erase(pos, dropped.find('\n', pos + 1) - pos);
  EXPECT_FALSE(vpfsim::parse_record(dropped).has_value());
}

TEST(RecordTest, HeadNamesScenarioBinaryAndTrajectoryExactly) {
  const vpfsim::RecordKeys k{"fnv1a64:00ff", "sha256:ab", ""};
  EXPECT_EQ(vpfsim::record_head(k),
            "# vpfsim seed record v2 scenario_hash=fnv1a64:00ff executable_sha256=sha256:ab "
            "trajectory_sha256=none");
  const auto back = vpfsim::parse_record_head(vpfsim::record_head(k));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->scenario_hash, k.scenario_hash);
  EXPECT_EQ(back->executable_sha256, k.executable_sha256);
  EXPECT_EQ(back->trajectory_sha256, "");
  // a record of an older vpfsim (v1, no binary) and malformed heads are not trusted
  for (const char* bad :
       {"# vpfsim seed record v1 scenario_hash=fnv1a64:00ff",
        "# vpfsim seed record v2 scenario_hash=h executable_sha256=e",
        "# vpfsim seed record v2 scenario_hash=h executable_sha256=e trajectory_sha256=t x=1",
        "# vpfsim seed record v2 executable_sha256=e scenario_hash=h trajectory_sha256=t",
        "# vpfsim seed record v2 scenario_hash= executable_sha256=e trajectory_sha256=t",
        "# vpfsim seed record v2 scenario_hash=none executable_sha256=e trajectory_sha256=t",
        "# vpfsim seed record v2 scenario_hash=h,x executable_sha256=e trajectory_sha256=t"}) {
    EXPECT_FALSE(vpfsim::parse_record_head(bad).has_value()) << bad;
  }
}

TEST(RecordTest, CrashRecordIsCompleteAndMarksEveryRobot) {
  const std::string text = vpfsim::make_crash_record(
      {"fnv1a64:1", "sha256:e", ""}, 5, {{"L", "leader"}, {"F", "follower"}}, "SIGSEGV");
  const auto rec = vpfsim::parse_record(text);
  ASSERT_TRUE(rec.has_value());
  EXPECT_TRUE(rec->crashed());
  EXPECT_EQ(rec->crash_reason, "SIGSEGV");
  EXPECT_FALSE(rec->time_s.has_value());
  // the columns appended after crash_reason (waiting_time_s, robots_blocked,
  // robots_circulation_failed, robots_delivered_fraction, deliveries_per_hour / blocked,
  // longest_still_s) stay empty
  EXPECT_EQ(rec->summary_line, "5,crashed,,,,,,2,,,,,,SIGSEGV,,,,,");
  ASSERT_EQ(rec->robot_lines.size(), 2U);
  EXPECT_EQ(rec->robot_lines[1], "5,1,F,follower,crashed,,,,,,,,,,,,,,");
}

TEST(RecordTest, AssembledFilesAreHeaderPlusRowsInOrder) {
  std::vector<vpfsim::SeedRecord> recs;
  for (const std::uint64_t s : {1ULL, 2ULL}) {
    recs.push_back(*vpfsim::parse_record(vpfsim::make_record({"h", "", ""}, fake_result(s))));
  }
  const std::string summary = vpfsim::assemble_summary(recs);
  bool term = false;
  const auto lines = vpfsim::split_lines(summary, &term);
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_TRUE(term);
  EXPECT_EQ(lines[0], vpfsim::kSummaryHeader);
  EXPECT_EQ(lines[1].substr(0, 2), "1,");
  EXPECT_EQ(lines[2].substr(0, 2), "2,");
  EXPECT_EQ(vpfsim::split_lines(vpfsim::assemble_robots(recs), nullptr).size(), 5U);
  const std::string traj = vpfsim::trajectory_csv(fake_result(3).trajectory, 0.1);
  EXPECT_EQ(traj.substr(0, traj.find('\n')), vpfsim::kTrajectoryHeader);
  // the time from the tick, no formation error without a slot, then seed, name and tick
  EXPECT_NE(traj.find("\n0.1,1,3.5,0,0,0,0,free,ok,0,,,-1,3,\"F,1\",1\n"), std::string::npos)
      << traj;
}

// Issue #17's honest metrics: circulation_failed is an outcome of its own, and a success in
// which a robot stood still for 10 s (method.md §5.3's stuck, any mode) is counted apart.
TEST(CompareTest, CountsCirculationFailuresAndTheMethodsStuckRule) {
  std::vector<vpfsim::SeedRecord> recs;
  const std::vector<std::pair<std::string, double>> seeds = {
      {"success", 2.0}, {"success", 12.5}, {"circulation_failed", 0.0}, {"success", 9.9}};
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    sim::SeedResult r = fake_result(k);
    r.outcome = seeds[k].first;
    for (auto& rb : r.robots) {
      rb.outcome = r.outcome;
      rb.longest_still_s = rb.robot == 1 ? seeds[k].second : 0.0;
    }
    recs.push_back(*vpfsim::parse_record(vpfsim::make_record({"h", "", ""}, r)));
  }
  vpfsim::PairStats p =
      vpfsim::pair_stats("s", "c", vpfsim::assemble_summary(recs), vpfsim::assemble_robots(recs));
  EXPECT_EQ(p.seeds, 4);
  // one pallet in 10 + 0.1 k s in seed k
  double per_hour = 0;
  for (int k = 0; k < 4; ++k) {
    per_hour += 3600.0 / (10.0 + 0.1 * k) / 4;
  }
  EXPECT_NEAR(p.deliveries_per_hour_mean, per_hour, 1e-9);
  EXPECT_EQ(p.successes, 3);
  EXPECT_EQ(p.outcomes.at("circulation_failed"), 1);
  EXPECT_EQ(p.still_runs, 1);
  EXPECT_EQ(p.successes_method_stuck, 2);
  EXPECT_LT(p.method_stuck_high, p.wilson_high);
  const std::string csv = vpfsim::compare_csv({p});
  const auto lines = vpfsim::split_lines(csv, nullptr);
  ASSERT_EQ(lines.size(), 2U);
  // the columns of issue #8 keep their places; issue #17's are appended
  EXPECT_EQ(lines[0].rfind("scenario,controller,seeds,successes,success_rate,success_low95,"
                           "success_high95,success,stuck,collision,timeout,crashed,time_median_s",
                           0),
            0U);
  EXPECT_NE(lines[0].find(",blocked_robots,circulation_failed,still_runs,"
                          "successes_method_stuck,method_stuck_low95,method_stuck_high95"),
            std::string::npos);
  EXPECT_NE(vpfsim::compare_md({p}, "").find("circulation_failed 1"), std::string::npos);
  // deliveries per hour: always in the CSV, in the Markdown only for a continuous mission
  EXPECT_NE(lines[0].find(",method_stuck_high95,deliveries_per_hour_mean"), std::string::npos);
  EXPECT_EQ(vpfsim::compare_md({p}, "").find("deliveries / h"), std::string::npos);
  p.continuous = true;
  const std::string md = vpfsim::compare_md({p}, "");
  EXPECT_NE(md.find("| deliveries / h |\n"), std::string::npos) << md;
  EXPECT_NE(md.find(" | 355 |\n"), std::string::npos) << md;
}

TEST(HashTest, Fnv1a64KnownVectors) {
  EXPECT_EQ(vpfsim::fnv1a64(""), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(vpfsim::fnv1a64("a"), "fnv1a64:af63dc4c8601ec8c");
  EXPECT_EQ(vpfsim::fnv1a64("foobar"), "fnv1a64:85944171f73967e8");
}

// ---- JSON
// -----------------------------------------------------------------------------------------

TEST(JsonTest, DumpParsesBack) {
  vpfsim::Json o = vpfsim::Json::object();
  o["s"] = vpfsim::Json("a \"q\"\n\\ \x01 é");
  o["n"] = vpfsim::json_number(0.1);
  o["i"] = vpfsim::Json(std::uint64_t{18446744073709551615ULL});
  o["nan"] = vpfsim::json_number(std::nan(""));
  o["b"] = vpfsim::Json(false);
  vpfsim::Json a = vpfsim::Json::array();
  a.push_back(vpfsim::Json(1));
  a.push_back(vpfsim::Json::object());
  o["a"] = a;
  const auto back = vpfsim::json_parse(vpfsim::json_pretty(o));
  ASSERT_TRUE(back.has_value()) << vpfsim::json_pretty(o);
  EXPECT_EQ(vpfsim::json_string(back, "s"), std::string("a \"q\"\n\\ \x01 é"));
  EXPECT_EQ(vpfsim::json_find(back, "n")->get<double>(), 0.1);
  EXPECT_EQ(vpfsim::json_find(back, "i")->dump(), "18446744073709551615");
  EXPECT_TRUE(vpfsim::json_find(back, "nan")->is_null());  // JSON has no NaN
  EXPECT_EQ(vpfsim::json_bool(back, "b"), false);
  EXPECT_EQ(vpfsim::json_find(back, "a")->size(), 2U);
  EXPECT_EQ(vpfsim::json_pretty(*back), vpfsim::json_pretty(o));
  // vpfsim's layout: 2-space indent, arrays of scalars on one line
  vpfsim::Json l = vpfsim::Json::object();
  l["seeds"] = vpfsim::Json::array({1, 2});
  l["o"] = vpfsim::Json::object();
  l["o"]["k"] = "v";
  EXPECT_EQ(vpfsim::json_pretty(l),
            "{\n  \"seeds\": [1, 2],\n  \"o\": {\n    \"k\": \"v\"\n  }\n}\n");
}

// The manifests' bytes did not change when nlohmann-json replaced the hand-written writer
// (issue #18): golden/manifest_layout.json is what the old writer made of this tree.
TEST(JsonTest, LayoutIsByteForByteTheOldWritersLayout) {
  vpfsim::Json m = vpfsim::Json::object();
  m["format"] = "vpfsim-run";
  m["format_version"] = 2;
  m["status"] = "complete";
  m["binary"] = vpfsim::Json::object();
  m["binary"]["commit"] = nullptr;
  m["binary"]["dirty"] = false;
  m["scenario"] = vpfsim::Json::object();
  m["scenario"]["canonical"] = "# text\n[run]\nname = \"q\\\\\" \t\x01 é ü\n";
  vpfsim::Json o = vpfsim::Json::object();
  o["key"] = "a.b";
  o["value"] = "'x'";
  m["overrides"] = vpfsim::Json::array({o});
  m["argv"] = vpfsim::Json::array({"vpfsim", "--seeds", "0:3"});
  m["empty_array"] = vpfsim::Json::array();
  m["empty_object"] = vpfsim::Json::object();
  m["count"] = 18446744073709551615ULL;
  m["neg"] = -42;
  m["x"] = vpfsim::json_number(0.1);
  m["y"] = vpfsim::json_number(1e-7);
  m["z"] = vpfsim::json_number(123456.5);
  vpfsim::Json e0 = vpfsim::Json::object();
  e0["seed"] = 0;
  e0["outcome"] = "success";
  e0["wall_s"] = vpfsim::json_number(0.25);
  vpfsim::Json e1 = vpfsim::Json::object();
  e1["seed"] = 1;
  e1["host"] = nullptr;
  m["seed_status"] = vpfsim::Json::array({e0, e1});
  EXPECT_EQ(vpfsim::json_pretty(m),
            slurp(fs::path(VPF_APP_TEST_DIR) / "golden" / "manifest_layout.json"));
}

TEST(JsonTest, RejectsGarbageAndDeepNesting) {
  for (const char* bad : {"", "{", "{\"a\":}", "[1,]", "{\"a\" 1}", "tru", "\"\\x\"", "1 2",
                          "{\"a\":1}x", "\"unterminated", "[\"\x01\"]"}) {
    EXPECT_FALSE(vpfsim::json_parse(bad).has_value()) << bad;
  }
  EXPECT_FALSE(vpfsim::json_parse(std::string(10000, '[') + std::string(10000, ']')).has_value());
  EXPECT_TRUE(vpfsim::json_parse(std::string(10, '[') + std::string(10, ']')).has_value());
}

TEST(JsonTest, SkippedTopLevelMemberIsCheckedButNotKept) {
  const std::string text =
      R"({"identity": {"seed_status": 1}, "seed_status": [{"seed": 0}, {"seed": 1}], "z": 2})";
  const auto head = vpfsim::json_parse(text, "seed_status");
  ASSERT_TRUE(head.has_value());
  EXPECT_EQ(vpfsim::json_find(head, "seed_status"), nullptr);
  EXPECT_EQ(vpfsim::json_find(head, "z")->get<double>(),
            2.0);  // what follows the skipped member is read
  EXPECT_NE(vpfsim::json_find(vpfsim::json_find(head, "identity"), "seed_status"),
            nullptr);  // only at the top level
  EXPECT_EQ(vpfsim::json_parse(text)->size(), 3U);
  // a broken or too deep skipped member still fails the whole parse
  EXPECT_FALSE(vpfsim::json_parse(R"({"seed_status": [{"seed": }]})", "seed_status"));
  EXPECT_FALSE(vpfsim::json_parse(
      "{\"seed_status\": " + std::string(100, '[') + std::string(100, ']') + "}", "seed_status"));
}

// ---- table
// ----------------------------------------------------------------------------------------

TEST(ReportTest, PercentileAndTable) {
  EXPECT_EQ(vpfsim::percentile({5, 1, 3, 2, 4}, 95), 5);
  EXPECT_EQ(vpfsim::percentile({5, 1, 3, 2, 4}, 50), 3);
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) {
    v.push_back(i);
  }
  EXPECT_EQ(vpfsim::percentile(v, 95), 95);
  EXPECT_TRUE(std::isnan(vpfsim::percentile({}, 95)));
  std::vector<vpfsim::SeedRecord> recs;
  for (const std::uint64_t s : {0ULL, 1ULL, 3ULL}) {
    recs.push_back(*vpfsim::parse_record(vpfsim::make_record({"h", "", ""}, fake_result(s))));
  }
  vpfsim::TableInput in;
  in.title = "t";
  in.out_dir = "runs/x";
  in.binary = "vpf 9.9.9, commit 0123456789ab, executable sha256:0123456789abcdef";
  const std::string t = vpfsim::render_table(in, recs);
  EXPECT_NE(t.find("success rate   2/3 (66.7 %)"), std::string::npos) << t;
  // per robot too, and the identity of the binary that made the numbers
  EXPECT_NE(t.find("robots         5/6 succeeded (83.3 %)"), std::string::npos) << t;
  EXPECT_NE(t.find("binary         vpf 9.9.9, commit 0123456789ab, executable sha256:"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("outcomes       stuck 1, success 2"), std::string::npos) << t;
  EXPECT_NE(t.find("collisions     2 in 2 seeds"), std::string::npos) << t;
  EXPECT_NE(t.find("runs/x/"), std::string::npos) << t;
}

// ---- slurm script
// ---------------------------------------------------------------------------------

TEST(SlurmTest, ScriptStaysBelowMaxArraySizeAndChainsTheMerge) {
  vpfsim::SlurmOptions o;
  o.exe = "/opt/vpf/bin/vpfsim";
  o.scenario = "narrow_passage";
  o.scenario_name = "narrow_passage";
  o.seeds_spec = "0:10000";
  o.seed_count = 10000;
  o.overrides = {{"controller.k_t", "0.3"}, {"name", "it's"}};
  o.trajectories = false;
  o.tasks = 1000;
  o.out = "/scratch/np run";
  o.max_running = 50;
  const std::string s = vpfsim::slurm_script(o);
  EXPECT_NE(s.find("#SBATCH --array=0-999%50\n"), std::string::npos) << s;
  EXPECT_NE(s.find("--dependency=afterok:\"$ARRAY_JOB\""), std::string::npos);
  EXPECT_NE(s.find("merge \"$OUT\"/shards/* --out \"$OUT\""), std::string::npos);
  EXPECT_NE(s.find("--no-trajectories"), std::string::npos);
  EXPECT_NE(s.find("--set 'controller.k_t=0.3'"), std::string::npos);
  EXPECT_NE(s.find("--set 'name=it'\\''s'"), std::string::npos);
  EXPECT_NE(s.find("OUT='/scratch/np run'"), std::string::npos);
  EXPECT_NE(s.find("--resume"), std::string::npos);
  // the task takes its shard from the array environment (no --shard in the task command)
  const auto task = s.find("\"$VPFSIM\" --scenario");
  ASSERT_NE(task, std::string::npos) << s;
  const std::string task_line = s.substr(task, s.find('\n', task) - task);
  EXPECT_EQ(task_line.find("--shard"), std::string::npos) << task_line;
  EXPECT_NE(task_line.find("--seeds '0:10000'"), std::string::npos) << task_line;
  o.tasks = 1001;
  EXPECT_THROW((void)vpfsim::slurm_script(o), vpfsim::UsageError);
  o.tasks = 0;
  EXPECT_THROW((void)vpfsim::slurm_script(o), vpfsim::UsageError);
}

// ---- the runner with a fake simulator
// -------------------------------------------------------------

vpfsim::RunPlan fake_plan(const fs::path& out, const Seeds& seeds, int jobs) {
  vpfsim::RunPlan p;
  p.scenario_name = "fake";
  p.canonical = "fake scenario";
  p.hash = vpfsim::fnv1a64(p.canonical);
  p.all_seeds = seeds;
  p.seeds = seeds;
  p.seeds_spec = vpfsim::format_seed_list(seeds);
  p.robots = {{"L", "leader"}, {"F,1", "follower"}};
  p.jobs = jobs;
  p.out = out;
  p.binary.sha256 = "sha256:fake-binary";
  return p;
}

sim::SeedResult fake_run(std::uint64_t seed, const sim::SampleSink& /*on_sample*/) {
  if (seed == 13) {
    std::abort();  // a dependency aborting inside one seed
  }
  return fake_result(seed);
}

std::map<std::string, std::string> tree(const fs::path& d) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    const std::string rel = fs::relative(e.path(), d).string();
    if (e.is_regular_file() && rel != "manifest.json" && e.path().extension() != ".json") {
      out[rel] = slurp(e.path());
    }
  }
  return out;
}

// A sink-streaming fake: the samples go through the runner's sink as a real seed's do.
sim::SeedResult streaming_run(std::uint64_t seed, const sim::SampleSink& on_sample) {
  sim::SeedResult r = fake_result(seed);
  if (on_sample) {
    for (const auto& s : r.trajectory) {
      on_sample(s);
    }
  }
  r.trajectory.clear();
  return r;
}

TEST(RunnerTest, StreamedTrajectoriesEqualTheBufferedOnesAndTheRecordNamesTheirHash) {
  const fs::path a = fresh_dir("stream_a");
  const fs::path b = fresh_dir("stream_b");
  const Seeds seeds{1, 2};
  (void)vpfsim::execute(fake_plan(a, seeds, 1), fake_run);
  (void)vpfsim::execute(fake_plan(b, seeds, 2), streaming_run);
  EXPECT_EQ(tree(a), tree(b));
  const std::string traj = slurp(b / "trajectories" / "seed_000002.csv");
  EXPECT_EQ(traj, vpfsim::trajectory_csv(fake_result(2).trajectory, 0.1));
  const auto rec = vpfsim::parse_record(slurp(b / "seeds" / "seed_000002.csv"));
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->trajectory_sha256, vpfsim::sha256_hex(traj));
  EXPECT_EQ(rec->executable_sha256, "sha256:fake-binary");
  // a finished run leaves no lock file behind
  EXPECT_FALSE(fs::exists(b / ".lock"));
  // the manifest names the binary and the content hash of every output it lists
  const auto m = vpfsim::json_parse(slurp(b / "manifest.json"));
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(vpfsim::json_find(m, "format_version")->dump(), "2");
  EXPECT_EQ(vpfsim::json_string(vpfsim::json_find(m, "binary"), "executable_sha256"),
            std::optional<std::string>("sha256:fake-binary"));
  EXPECT_EQ(vpfsim::json_string(vpfsim::json_find(m, "outputs"), "summary.csv"),
            vpfsim::sha256_file(b / "summary.csv"));
  EXPECT_EQ(vpfsim::json_string(vpfsim::json_find(m, "outputs"), "robots.csv"),
            vpfsim::sha256_file(b / "robots.csv"));
  EXPECT_EQ(vpfsim::json_string(vpfsim::json_find(m, "seed_status")->at(1), "trajectory_sha256"),
            std::optional<std::string>(vpfsim::sha256_hex(traj)));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(RunnerTest, Sha256MatchesTheStandardVectors) {
  EXPECT_EQ(vpfsim::sha256_hex(""),
            "sha256:e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(vpfsim::sha256_hex("abc"),
            "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  vpfsim::Sha256 pieces;
  pieces.update("a");
  pieces.update("bc");
  EXPECT_EQ(pieces.hex(), vpfsim::sha256_hex("abc"));
}

TEST(ResourcesTest, RefusesASeedThatCannotFitAndCutsJobsThatCannot) {
  std::string note;
  vpfsim::MemoryLimits unlimited;
  EXPECT_EQ(vpfsim::plan_workers(1ULL << 30, 8, unlimited, note), 8);
  EXPECT_TRUE(note.empty());
  vpfsim::MemoryLimits ulimit_v;
  ulimit_v.address_space = 3'000'000'000ULL;
  ulimit_v.physical = 24'000'000'000ULL;
  try {
    (void)vpfsim::plan_workers(4'800'000'000ULL, 1, ulimit_v, note);
    ADD_FAILURE() << "a 4.8 GB seed accepted under a 3 GB limit";
  } catch (const vpfsim::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("about 4.8 GB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ulimit -v"), std::string::npos) << e.what();
  }
  vpfsim::MemoryLimits machine;
  machine.physical = 24'000'000'000ULL;
  EXPECT_THROW((void)vpfsim::plan_workers(30'000'000'000ULL, 1, machine, note), vpfsim::UsageError);
  EXPECT_EQ(vpfsim::plan_workers(10'000'000'000ULL, 8, machine, note), 2);
  EXPECT_NE(note.find("2 of the 8 jobs"), std::string::npos) << note;
}

TEST(RunnerTest, OutputsDoNotDependOnJobsAndAbortCostsOneSeed) {
  const fs::path d1 = fresh_dir("run_j1");
  const fs::path d3 = fresh_dir("run_j3");
  const Seeds seeds = vpfsim::parse_seed_spec("10:16");
  const auto r1 = vpfsim::execute(fake_plan(d1, seeds, 1), fake_run);
  const auto r3 = vpfsim::execute(fake_plan(d3, seeds, 3), fake_run);
  EXPECT_EQ(r1.crashed, 1);
  EXPECT_EQ(r3.crashed, 1);
  ASSERT_EQ(r1.records.size(), 6U);
  EXPECT_EQ(r1.records[3].seed, 13U);
  EXPECT_EQ(r1.records[3].crash_reason, "SIGABRT");
  EXPECT_EQ(r1.records[4].outcome, fake_result(14).outcome);
  const auto t1 = tree(d1);
  EXPECT_EQ(t1, tree(d3));
  EXPECT_EQ(t1.count("trajectories/seed_000013.csv"), 0U);  // a crashed seed has no trajectory
  EXPECT_EQ(t1.count("trajectories/seed_000014.csv"), 1U);
  EXPECT_EQ(t1.at("summary.csv").substr(0, vpfsim::kSummaryHeader.size()), vpfsim::kSummaryHeader);
  const auto m = vpfsim::json_parse(slurp(d1 / "manifest.json"));
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(vpfsim::json_string(m, "status"), std::string("crashed"));
  EXPECT_EQ(vpfsim::json_find(m, "seed_status")->size(), 6U);
  fs::remove_all(d1);
  fs::remove_all(d3);
}

TEST(RunnerTest, StreamedManifestHasTheBytesOfTheJsonTree) {
  const fs::path d = fresh_dir("manifest_stream");
  const Seeds seeds = vpfsim::parse_seed_spec("11:16");  // 13 crashes: crash_reason entry
  const auto plan = fake_plan(d, seeds, 2);
  const auto r = vpfsim::execute(plan, fake_run);
  ASSERT_EQ(r.records.size(), seeds.size());
  // the report holds only what the table needs: no row text per seed
  for (const auto& rec : r.records) {
    EXPECT_TRUE(rec.summary_line.empty() && rec.robot_lines.empty() && rec.hash.empty());
  }
  vpfsim::Json extra = vpfsim::Json::object();
  extra["counts"] = vpfsim::Json(5);
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, seeds.size()}) {
    const std::vector<vpfsim::SeedRecord> recs(r.records.begin(),
                                               r.records.begin() + static_cast<std::ptrdiff_t>(n));
    vpfsim::Json tree = vpfsim::manifest_head(plan, "complete", "S", "F", 1.5, extra);
    vpfsim::Json entries = vpfsim::Json::array();
    for (const auto& rec : recs) {
      entries.push_back(vpfsim::seed_entry(vpfsim::RunPaths(d), rec));
    }
    tree["seed_status"] = entries;
    vpfsim::write_manifest(plan, "complete", "S", "F", 1.5, extra, recs);
    const std::string text = slurp(d / "manifest.json");
    EXPECT_EQ(text, vpfsim::json_pretty(tree)) << n << " entries";
    const auto back = vpfsim::json_parse(text);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(vpfsim::json_find(back, "seed_status")->size(), n);
  }
  EXPECT_NE(slurp(d / "manifest.json").find("\"crash_reason\": \"SIGABRT\""), std::string::npos);
  fs::remove_all(d);
}

TEST(RunnerTest, ResumeSkipsDoneSeedsAndRedoesPartialOnes) {
  const fs::path ref = fresh_dir("resume_ref");
  const fs::path d = fresh_dir("resume");
  const Seeds seeds{1, 2, 3, 4};
  (void)vpfsim::execute(fake_plan(ref, seeds, 2), fake_run);
  // a run killed mid-way: seed 1 done, seed 2 has a trajectory but no record, seed 3 only temps,
  // and neither summary nor manifest exists
  fs::create_directories(d / "seeds");
  fs::create_directories(d / "trajectories");
  fs::copy_file(ref / "seeds" / "seed_000001.csv", d / "seeds" / "seed_000001.csv");
  fs::copy_file(ref / "trajectories" / "seed_000001.csv", d / "trajectories" / "seed_000001.csv");
  vpfsim::atomic_write(d / "trajectories" / "seed_000002.csv", "stale partial");
  vpfsim::atomic_write(d / "seeds" / "seed_000003.csv.tmp.999.0", "# vpfsim seed record v2");
  vpfsim::atomic_write(d / "summary.csv.tmp.999.1", "seed,");
  auto plan = fake_plan(d, seeds, 2);
  plan.resume = true;
  EXPECT_NO_THROW(vpfsim::check_resumable(plan));
  const auto r = vpfsim::execute(plan, fake_run);
  EXPECT_EQ(r.resumed, 1);
  EXPECT_EQ(r.ran, 3);
  EXPECT_EQ(tree(d), tree(ref));
  // a different scenario is refused, before anything is touched
  auto other = fake_plan(d, seeds, 2);
  other.hash = vpfsim::fnv1a64("other");
  EXPECT_THROW(vpfsim::check_resumable(other), vpfsim::UsageError);
  auto other_seeds = fake_plan(d, Seeds{1, 2}, 2);
  EXPECT_THROW(vpfsim::check_resumable(other_seeds), vpfsim::UsageError);
  fs::remove_all(ref);
  fs::remove_all(d);
}

TEST(RunnerTest, ResumeRedoesATrajectoryThatIsNotTheOneItsRecordNames) {
  const fs::path ref = fresh_dir("resume_hash_ref");
  const fs::path d = fresh_dir("resume_hash");
  const Seeds seeds{1, 2, 3};
  (void)vpfsim::execute(fake_plan(ref, seeds, 2), fake_run);
  (void)vpfsim::execute(fake_plan(d, seeds, 2), fake_run);
  // a truncated trajectory (the disk, a copy cut short) and an edited one
  const std::string t2 = slurp(d / "trajectories" / "seed_000002.csv");
  vpfsim::atomic_write(d / "trajectories" / "seed_000002.csv", t2.substr(0, t2.size() / 2));
  vpfsim::atomic_write(d / "trajectories" / "seed_000003.csv",
                       slurp(d / "trajectories" / "seed_000001.csv"));
  auto plan = fake_plan(d, seeds, 2);
  plan.resume = true;
  const auto r = vpfsim::execute(plan, fake_run);
  EXPECT_EQ(r.resumed, 1);
  EXPECT_EQ(r.ran, 2);
  EXPECT_EQ(tree(d), tree(ref));
  fs::remove_all(ref);
  fs::remove_all(d);
}

TEST(RunnerTest, ResumeAndMergeRefuseAnotherBinary) {
  const fs::path d = fresh_dir("other_binary");
  const fs::path s1 = fresh_dir("other_binary_s1");
  const Seeds seeds{1, 2};
  auto shard0 = fake_plan(d, seeds, 1);
  shard0.shard = Shard{0, 2};
  shard0.seeds = vpfsim::shard_seeds(seeds, *shard0.shard);
  (void)vpfsim::execute(shard0, fake_run);
  auto rebuilt = shard0;
  rebuilt.binary.sha256 = "sha256:rebuilt";
  rebuilt.resume = true;
  try {
    vpfsim::check_resumable(rebuilt);
    ADD_FAILURE() << "resumed with another binary";
  } catch (const vpfsim::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("another vpfsim binary"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)vpfsim::execute(rebuilt, fake_run), vpfsim::UsageError);
  // the other shard, from the rebuilt binary: merge refuses, writing nothing
  auto shard1 = fake_plan(s1, seeds, 1);
  shard1.shard = Shard{1, 2};
  shard1.seeds = vpfsim::shard_seeds(seeds, *shard1.shard);
  shard1.binary.sha256 = "sha256:rebuilt";
  (void)vpfsim::execute(shard1, fake_run);
  const fs::path out = d.parent_path() / (d.filename().string() + "_merged");
  fs::remove_all(out);
  try {
    (void)vpfsim::merge_runs({d, s1}, out, {}, vpfsim::BinaryIdentity{});
    ADD_FAILURE() << "merged shards of two binaries";
  } catch (const vpfsim::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("another vpfsim binary"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(d);
  fs::remove_all(s1);
}

TEST(RunnerTest, OverwriteRemovesOnlyWhatTheRunRecorded) {
  const fs::path d = fresh_dir("overwrite_own");
  (void)vpfsim::execute(fake_plan(d, Seeds{1, 2, 3}, 2), fake_run);
  // a user's files beside the outputs, some named like ours but of no seed of the run
  vpfsim::atomic_write(d / "seeds" / "mine.txt", "42");
  vpfsim::atomic_write(d / "trajectories" / "gps.csv", "x");
  vpfsim::atomic_write(d / "trajectories" / "seed_000009.csv", "not of this run");
  vpfsim::atomic_write(d / "notes.md", "keep");
  auto plan = fake_plan(d, Seeds{2}, 1);
  plan.overwrite = true;
  (void)vpfsim::execute(plan, fake_run);
  EXPECT_EQ(slurp(d / "seeds" / "mine.txt"), "42");
  EXPECT_EQ(slurp(d / "trajectories" / "gps.csv"), "x");
  EXPECT_EQ(slurp(d / "trajectories" / "seed_000009.csv"), "not of this run");
  EXPECT_EQ(slurp(d / "notes.md"), "keep");
  EXPECT_FALSE(fs::exists(d / "seeds" / "seed_000001.csv"));
  EXPECT_FALSE(fs::exists(d / "trajectories" / "seed_000003.csv"));
  EXPECT_TRUE(fs::exists(d / "seeds" / "seed_000002.csv"));
  // a directory without a vpfsim manifest is not cleared at all, whatever it holds
  const fs::path foreign = fresh_dir("overwrite_foreign");
  fs::create_directories(foreign / "seeds");
  vpfsim::atomic_write(foreign / "seeds" / "seed_000001.csv", "mine");
  vpfsim::atomic_write(foreign / "manifest.json", "{\"format\": \"someone-else\"}");
  auto p2 = fake_plan(foreign, Seeds{1}, 1);
  p2.overwrite = true;
  EXPECT_THROW((void)vpfsim::execute(p2, fake_run), vpfsim::UsageError);
  EXPECT_EQ(slurp(foreign / "seeds" / "seed_000001.csv"), "mine");
  EXPECT_FALSE(fs::exists(foreign / ".lock"));  // a refused run leaves no trace
  fs::remove_all(d);
  fs::remove_all(foreign);
}

TEST(RunnerTest, ShardsMergeIntoTheSingleRun) {
  const fs::path whole = fresh_dir("merge_whole");
  const fs::path s0 = fresh_dir("merge_s0");
  const fs::path s1 = fresh_dir("merge_s1");
  const fs::path out = fresh_dir("merge_out");
  const Seeds seeds{0, 1, 2, 3, 4, 5, 6};
  (void)vpfsim::execute(fake_plan(whole, seeds, 2), fake_run);
  for (std::uint64_t k = 0; k < 2; ++k) {
    auto p = fake_plan(k == 0 ? s0 : s1, seeds, 2);
    p.shard = Shard{k, 2};
    p.seeds = vpfsim::shard_seeds(seeds, *p.shard);
    (void)vpfsim::execute(p, fake_run);
  }
  // one shard alone is incomplete: refused, nothing written
  const fs::path none = out / "none";
  EXPECT_THROW((void)vpfsim::merge_runs({s0}, none, {}, vpfsim::BinaryIdentity{}),
               vpfsim::MergeError);
  EXPECT_FALSE(fs::exists(none));
  (void)vpfsim::merge_runs({s0, s1}, out, {}, vpfsim::BinaryIdentity{});
  const auto first = tree(out);
  EXPECT_EQ(first, tree(whole));
  (void)vpfsim::merge_runs({s1, s0}, out, {}, vpfsim::BinaryIdentity{});  // idempotent
  EXPECT_EQ(tree(out), first);
  // the merged manifest describes the whole campaign, so it resumes like a single run
  auto p = fake_plan(out, seeds, 1);
  EXPECT_NO_THROW(vpfsim::check_resumable(p));
  for (const auto& d : {whole, s0, s1, out}) {
    fs::remove_all(d);
  }
}

}  // namespace
}  // namespace vpf
