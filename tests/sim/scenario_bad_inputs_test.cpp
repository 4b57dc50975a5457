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

/// The message of the ScenarioError that loading `text` as `file` throws ("" if it loads).
std::string load_error(const std::string& text, const std::string& file = "many.toml") {
  try {
    (void)sim::load_scenario_text(text, file);
  } catch (const sim::ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t nl = s.find('\n'); nl != std::string::npos; nl = s.find('\n', start)) {
    out.push_back(s.substr(start, nl - start));
    start = nl + 1;
  }
  out.push_back(s.substr(start));
  return out;
}

const char* const kValid = R"(description = "two robots"
[world]
min = [0, 0]
max = [10, 10]
[termination]
t_max = 60
[[robots]]
name = "A"
role = "single"
start = { x = 1.0, y = 1.0, theta_deg = 0 }
goal = [9.0, 9.0]
[[robots]]
name = "B"
role = "single"
start = { x = 1.0, y = 5.0, theta_deg = 0 }
goal = [9.0, 5.0]
[[obstacles]]
name = "box"
shape = "box"
center = [5.0, 2.0]
half_extents = [0.5, 0.5]
)";

/// `text` with the first `what` replaced by `with`.
std::string edit(std::string text, const std::string& what, const std::string& with) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return at == std::string::npos ? text : text.replace(at, what.size(), with);
}

TEST(ScenarioErrors, AllErrorsOfAFileAtOnceEachWithItsLocation) {
  ASSERT_EQ(load_error(kValid), "");
  std::string t = edit(kValid, "t_max = 60", "t_max = 60\nmode = \"al\"");
  t = edit(t, "theta_deg = 0 }\ngoal = [9.0, 9.0]", "theta = 0 }\ngoal = [9.0, 9.0]");
  t = edit(t, "goal = [9.0, 5.0]", "goal = [9.0, 5.0]\nnoise_sigmaa = 1");
  t = edit(t, "half_extents = [0.5, 0.5]", "half_extents = [0.5, -0.5]");
  t += "[comms]\nloss = 2\n";
  const std::string msg = load_error(t);
  const auto lines = lines_of(msg);
  ASSERT_EQ(lines.size(), 6U) << msg;
  // in the order of the file, each with its line and column
  EXPECT_EQ(lines[0].rfind("many.toml:7:8: termination.mode: unknown value \"al\"", 0), 0U) << msg;
  EXPECT_EQ(lines[1].rfind("many.toml:11:29: robots[0].start.theta: ", 0), 0U) << msg;
  EXPECT_EQ(lines[2].rfind("many.toml:18:1: robots[1].noise_sigmaa: unknown key", 0), 0U) << msg;
  EXPECT_EQ(lines[3].rfind("many.toml:23:16: ", 0), 0U) << msg;
  EXPECT_NE(lines[3].find("obstacles[0].half_extents"), std::string::npos) << msg;
  EXPECT_EQ(lines[4].rfind("many.toml:25:8: comms.loss: must be in [0, 1]", 0), 0U) << msg;
  EXPECT_EQ(lines.back(), "many.toml: 5 errors") << msg;
  // one error reads as before: one line, no count
  const std::string one = load_error(edit(kValid, "t_max = 60", "t_max = -1"));
  EXPECT_EQ(one.find('\n'), std::string::npos) << one;
  EXPECT_EQ(one.rfind("many.toml:6:9: termination.t_max: ", 0), 0U) << one;
}

TEST(ScenarioErrors, ATableThatDependsOnAFailedOneIsNotReadSoNoErrorEchoesAnother) {
  // the obstacle fails, so the event naming it is not checked against the obstacles read
  std::string t = edit(kValid, "half_extents = [0.5, 0.5]", "half_extents = [0.5, -0.5]");
  t += "[[events]]\ntime = 5.0\naction = \"remove\"\nobstacle = \"box\"\n";
  const std::string msg = load_error(t);
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_NE(msg.find("obstacles[0].half_extents"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("events"), std::string::npos) << msg;
  // a bad world: nothing placed in it is checked, the other tables are
  std::string w = edit(kValid, "max = [10, 10]", "max = [-10, 10]");
  w += "[comms]\nloss = 2\n";
  const std::string wmsg = load_error(w);
  EXPECT_EQ(lines_of(wmsg).size(), 3U) << wmsg;
  EXPECT_NE(wmsg.find("world.max"), std::string::npos) << wmsg;
  EXPECT_NE(wmsg.find("comms.loss"), std::string::npos) << wmsg;
  EXPECT_EQ(wmsg.find("robots["), std::string::npos) << wmsg;
}

TEST(ScenarioErrors, AtMostTwentyAreShownAndTheLimitIsSaid) {
  std::string t = kValid;
  for (int i = 0; i < 30; ++i) {
    t += "[[robots]]\nname = \"R" + std::to_string(i) +
         "\"\nrole = \"single\"\nstart = { x = 2.0, y = 7.0, theta_deg = 0 }\ngoal = [9.0, 7.0]\n"
         "speeed = 1\n";
  }
  const std::string msg = load_error(t);
  const auto lines = lines_of(msg);
  ASSERT_EQ(lines.size(), 21U) << msg;
  EXPECT_NE(lines[0].find("robots[2].speeed"), std::string::npos) << msg;
  EXPECT_NE(lines[19].find("robots[21].speeed"), std::string::npos) << msg;
  EXPECT_EQ(lines.back(), "many.toml: 20 errors shown; reading stopped at the limit of 20") << msg;
}

}  // namespace
}  // namespace vpf
