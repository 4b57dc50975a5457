// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The public CSV primitives (vpf/sim/csv.hpp) and the trajectory schema (vpf/sim/trajectory.hpp):
/// what the writer writes, the reader reads back to the same values.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/csv.hpp>
#include <vpf/sim/trajectory.hpp>

#include <unistd.h>

namespace vpf::sim {
namespace {

namespace fs = std::filesystem;

fs::path write_temp(const std::string& name, const std::string& content) {
  const fs::path p =
      fs::temp_directory_path() / ("vpf_trajectory_csv_test_" + std::to_string(::getpid()) + name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

TEST(CsvTest, SplitsQuotedFieldsAndRefusesBrokenQuoting) {
  const auto f = csv::split_csv_line("a,\"b,\"\"c\"\"\",,d");
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(*f, (std::vector<std::string>{"a", "b,\"c\"", "", "d"}));
  EXPECT_FALSE(csv::split_csv_line("\"open").has_value());
  EXPECT_FALSE(csv::split_csv_line("a\"b").has_value());
  EXPECT_EQ(csv::csv_field("x,y"), "\"x,y\"");
  EXPECT_EQ(csv::parse_number<long long>("-12"), -12);
  EXPECT_FALSE(csv::parse_u64("-1").has_value());
  EXPECT_FALSE(csv::parse_double("1.5x").has_value());
}

TEST(CsvTest, AWholeNumberOfTicksPrintsAsItsTickCount) {
  EXPECT_EQ(csv::format_tick_multiple(229 * 0.1, 0.1), "22.9");  // the product: ...000002
  EXPECT_EQ(csv::format_ticks(229, 0.1), "22.9");
  EXPECT_NE(csv::format_double(229 * 0.1), "22.9");
  EXPECT_EQ(csv::format_tick_multiple(27.5 - 26.6, 0.1), "0.9");  // a difference of two times
  EXPECT_EQ(csv::format_tick_multiple(0, 0.1), "0");
  EXPECT_EQ(csv::format_tick_multiple(3 * 0.05, 0.05), "0.15");
  // not a whole number of ticks, or no period: the value itself
  EXPECT_EQ(csv::format_tick_multiple(0.123, 0.1), csv::format_double(0.123));
  EXPECT_EQ(csv::format_tick_multiple(229 * 0.1, 0), csv::format_double(229 * 0.1));
  EXPECT_EQ(csv::format_tick_multiple(-0.1, 0.1), csv::format_double(-0.1));
  EXPECT_EQ(csv::format_tick_multiple(1e300, 0.1), csv::format_double(1e300));
}

TEST(CsvTest, TicksTimesThePeriodPrintInDecimal) {
  // the product in double arithmetic is 23.400000000000002
  EXPECT_EQ(csv::format_double(234 * 0.1), "23.400000000000002");
  EXPECT_EQ(csv::format_ticks(234, 0.1), "23.4");
  EXPECT_EQ(csv::format_ticks(0, 0.1), "0");
  EXPECT_EQ(csv::format_ticks(240, 0.1), "24");
  EXPECT_EQ(csv::format_ticks(3, 0.05), "0.15");
  EXPECT_EQ(csv::format_ticks(7, 2.5e-7), "0.00000175");
  EXPECT_EQ(csv::format_ticks(12, 10), "120");
  EXPECT_EQ(csv::format_ticks(9'000'000, 0.1), "900000");
  // no integer form: as the double
  EXPECT_EQ(csv::format_ticks(-1, 0.1), csv::format_double(-0.1));
  // the period as it prints: 3 x 0.3333333333333333 (what a reader of the period computes)
  EXPECT_EQ(csv::format_ticks(3, 1.0 / 3.0), "0.9999999999999999");
  // every tick of a long seed reads back to the double the simulator used, within an ulp
  for (long long k = 0; k < 20000; k += 7) {
    const double t = static_cast<double>(k) * 0.1;
    const double back = *csv::parse_double(csv::format_ticks(k, 0.1));
    EXPECT_LE(std::abs(back - t), 2 * std::numeric_limits<double>::epsilon() * std::max(1.0, t));
  }
}

TEST(TrajectoryCsvTest, HeaderHasItsColumnsAndTheOldHeadersAreItsPrefixes) {
  const auto f = csv::split_csv_line(kTrajectoryCsvHeader);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->size(), kTrajectoryCsvColumns);
  EXPECT_EQ(f->at(12), "target");
  EXPECT_EQ(f->at(13), "seed");
  EXPECT_EQ(f->at(14), "name");
  EXPECT_EQ(f->at(15), "tick");
  EXPECT_EQ(std::string(kTrajectoryCsvHeaderBeforeTarget) + ",target",
            kTrajectoryCsvHeaderBeforeSeed);
  EXPECT_EQ(std::string(kTrajectoryCsvHeaderBeforeSeed) + ",seed,name,tick", kTrajectoryCsvHeader);
}

TEST(TrajectoryCsvTest, WhatTheWriterWritesReadsBackToTheSameValues) {
  std::vector<TrajectorySample> in(2);
  in[0] = {0.1, 0, 1.25, -2.5, 0.3, 0.4, -0.05, "free", "ok", 0.3, 0, 0, -1, 7, "L", 1};
  in[1] = {
      0.1,  1,     3, 4, -3.1,  0, 0.2, "follow,odd", "ok", std::numeric_limits<double>::infinity(),
      0.01, -0.02, 0, 7, "F 1", 1};
  const std::string text = csv::trajectory_csv(in, 0.1);
  const fs::path p = write_temp("rt.csv", text);
  const std::vector<TrajectorySample> out = read_trajectory_csv(p.string());
  fs::remove(p);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(csv::trajectory_row(out[i], 0.1), csv::trajectory_row(in[i], 0.1)) << i;
  }
  EXPECT_EQ(out[1].mode, "follow,odd");
  EXPECT_TRUE(std::isinf(out[1].clearance_m));
  EXPECT_EQ(out[0].target, -1);
  EXPECT_EQ(out[1].seed, 7U);
  EXPECT_EQ(out[1].name, "F 1");
  EXPECT_EQ(out[1].tick, 1);
  // a robot without a slot has no formation error (empty, not 0); a follower has one
  EXPECT_NE(text.find("\n0.1,0,1.25,-2.5,0.3,0.4,-0.05,free,ok,0.3,,,-1,7,L,1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(",0.01,-0.02,0,7,F 1,1\n"), std::string::npos) << text;
}

TEST(TrajectoryCsvTest, FilesOfEarlierVersionsStillRead) {
  const fs::path p = write_temp("old.csv", std::string(kTrajectoryCsvHeaderBeforeSeed) +
                                               "\n0.5,1,1,2,0,0,0,free,ok,0,0.1,0,0\n");
  const auto s = read_trajectory_csv(p.string());
  ASSERT_EQ(s.size(), 1U);
  EXPECT_EQ(s[0].tick, -1);  // unknown: written from time_s again
  EXPECT_EQ(s[0].target, 0);
  EXPECT_EQ(csv::trajectory_row(s[0], 0.1), "0.5,1,1,2,0,0,0,free,ok,0,0.1,0,0,0,,-1");
  const fs::path q = write_temp("older.csv", std::string(kTrajectoryCsvHeaderBeforeTarget) +
                                                 "\n0.5,1,1,2,0,0,0,free,ok,0,0,0\n");
  EXPECT_EQ(read_trajectory_csv(q.string()).at(0).target, -1);
  fs::remove(p);
  fs::remove(q);
}

TEST(TrajectoryCsvTest, ABrokenQuoteIsRefusedWithPathAndLine) {
  const fs::path p = write_temp(
      "q.csv", std::string(kTrajectoryCsvHeader) + "\n0,0,1,2,0,0,0,fr\"ee,ok,0,0,0,-1,0,L,0\n");
  try {
    (void)read_trajectory_csv(p.string());
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("q.csv:2: bad quoting"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

}  // namespace
}  // namespace vpf::sim
