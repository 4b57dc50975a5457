// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The bad-input catalogue of issue #10: every file of tests/bad_inputs/ is rejected with a
// ScenarioError whose message holds "file:line:col: " and the offending key (expected.txt).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(VPF_SOURCE_DIR) / "tests" / "bad_inputs";

struct Case {
  std::string file;
  std::string needle;  // must follow the file name in the message
};

std::vector<Case> read_expected() {
  std::vector<Case> out;
  std::ifstream in(kDir / "expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos) {
      ADD_FAILURE() << "expected.txt: no TAB in line: " << line;
      continue;
    }
    out.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  return out;
}

TEST(ScenarioBadInputsTest, CatalogueCoversEveryFileAndEveryKindOfIssue10) {
  const std::vector<Case> cases = read_expected();
  std::set<std::string> listed;
  for (const Case& c : cases) {
    EXPECT_TRUE(listed.insert(c.file).second) << "listed twice: " << c.file;
  }
  std::set<std::string> present;
  for (const auto& e : fs::directory_iterator(kDir)) {
    if (e.path().extension() == ".toml") {
      present.insert(e.path().filename().string());
    }
  }
  EXPECT_EQ(listed, present) << "expected.txt and the .toml files of tests/bad_inputs differ";
  // the kinds of mistake issue #10 names, each with at least one file
  for (const char* kind : {"syntax_error",
                           "unknown_key",
                           "wrong_type",
                           "nan",
                           "inf",
                           "negative_size",
                           "zero_radius",
                           "polygon_clockwise",
                           "polygon_degenerate",
                           "polygon_too_many_vertices",
                           "polygon_self_intersecting",
                           "start_inside_station",
                           "start_inside_robot",
                           "goal_inside_obstacle",
                           "vmax_dt_too_large",
                           "too_many_rays",
                           "empty",
                           "binary_garbage",
                           "huge_float",
                           "huge_integer",
                           "deep_nesting",
                           "duplicate_key",
                           "non_ascii",
                           "unknown_station",
                           "unknown_leader",
                           "leader_cycle"}) {
    EXPECT_EQ(present.count(std::string(kind) + ".toml"), 1u) << "missing kind: " << kind;
  }
  EXPECT_GE(cases.size(), 30u);
}

class ScenarioBadInput : public ::testing::TestWithParam<Case> {};

TEST_P(ScenarioBadInput, IsRejectedWithFileLineColAndKey) {
  const Case& c = GetParam();
  const std::string path = (kDir / c.file).string();
  try {
    (void)sim::load_scenario(path);
    FAIL() << c.file << " was accepted";
  } catch (const sim::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + c.needle), std::string::npos)
        << "message: " << what << "\nexpected it to contain: " << path + c.needle;
    // every location is file:line:col with positive numbers
    const std::string after = what.substr(path.size());
    ASSERT_GE(after.size(), 5u);
    EXPECT_EQ(after[0], ':');
    EXPECT_NE(after.find_first_of("123456789"), std::string::npos);
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is one line";
  } catch (const std::exception& e) {
    FAIL() << c.file << ": not a ScenarioError: " << e.what();
  }
}

// every override-loaded variant is rejected the same way (overrides are validated like the file)
TEST_P(ScenarioBadInput, IsRejectedAlsoWithHarmlessOverrides) {
  const Case& c = GetParam();
  const std::string path = (kDir / c.file).string();
  EXPECT_THROW((void)sim::load_scenario(path, {}, "vpf-reactive"), sim::ScenarioError);
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.file.substr(0, info.param.file.size() - 5);
  std::replace_if(
      n.begin(), n.end(),
      [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) == 0;
      },
      '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, ScenarioBadInput, ::testing::ValuesIn(read_expected()),
                         case_name);

}  // namespace
}  // namespace vpf
