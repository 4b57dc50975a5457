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

TEST(TrajectoryCsvTest, HeaderHasItsColumnsAndTheOldHeaderIsItsPrefix) {
  const auto f = csv::split_csv_line(kTrajectoryCsvHeader);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->size(), kTrajectoryCsvColumns);
  EXPECT_EQ(f->back(), "target");
  EXPECT_EQ(std::string(kTrajectoryCsvHeaderBeforeTarget) + ",target", kTrajectoryCsvHeader);
}

TEST(TrajectoryCsvTest, WhatTheWriterWritesReadsBackToTheSameValues) {
  std::vector<TrajectorySample> in(2);
  in[0] = {0.1, 0, 1.25, -2.5, 0.3, 0.4, -0.05, "free", "ok", 0.3, 0, 0, -1};
  in[1] = {
      0.1,  1,     3, 4, -3.1, 0, 0.2, "follow,odd", "ok", std::numeric_limits<double>::infinity(),
      0.01, -0.02, 0};
  const fs::path p = write_temp("rt.csv", csv::trajectory_csv(in));
  const std::vector<TrajectorySample> out = read_trajectory_csv(p.string());
  fs::remove(p);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(csv::trajectory_row(out[i]), csv::trajectory_row(in[i])) << i;
  }
  EXPECT_EQ(out[1].mode, "follow,odd");
  EXPECT_TRUE(std::isinf(out[1].clearance_m));
  EXPECT_EQ(out[0].target, -1);
}

TEST(TrajectoryCsvTest, ABrokenQuoteIsRefusedWithPathAndLine) {
  const fs::path p = write_temp(
      "q.csv", std::string(kTrajectoryCsvHeader) + "\n0,0,1,2,0,0,0,fr\"ee,ok,0,0,0,-1\n");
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
