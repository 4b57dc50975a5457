// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// compare_success.svg sizes itself to its content (issue #26): at least 500 px wide, the title
// unclipped, every controller in the legend and inside the picture, whatever the pairs.

#include <cstdlib>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compare.hpp"

namespace vpf {
namespace {

std::vector<vpfsim::PairStats> pairs(const std::vector<std::string>& scenarios,
                                     const std::vector<std::string>& controllers) {
  std::vector<vpfsim::PairStats> out;
  for (const auto& s : scenarios) {
    for (const auto& c : controllers) {
      vpfsim::PairStats p;
      p.scenario = s;
      p.controller = c;
      p.seeds = 3;
      p.successes = 2;
      p.success_rate = 2.0 / 3.0;
      vpfsim::wilson_interval(2, 3, p.wilson_low, p.wilson_high);
      out.push_back(p);
    }
  }
  return out;
}

double attr(const std::string& svg, const std::string& name) {
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(svg, r, std::regex("<svg[^>]* " + name + "=\"([0-9.]+)\""));
    return r;
  }();
  return m.empty() ? -1 : std::atof(m[1].str().c_str());
}

::testing::AssertionResult fits(const std::string& svg, const std::vector<std::string>& legend) {
  const double width = attr(svg, "width");
  const double height = attr(svg, "height");
  if (width < 500) {
    return ::testing::AssertionFailure() << "width " << width;
  }
  const std::string title = "Success rate per scenario and controller (95 % Wilson interval)";
  if (vpfsim::text_width(title, 16) > width) {
    return ::testing::AssertionFailure() << "title clipped at width " << width;
  }
  for (const auto& c : legend) {
    std::smatch m;
    const std::regex entry("<text x=\"([0-9.]+)\" y=\"([0-9.]+)\" font-size=\"12\">" + c +
                           "</text>");
    if (!std::regex_search(svg, m, entry)) {
      return ::testing::AssertionFailure() << "legend has no " << c;
    }
    const double x = std::atof(m[1].str().c_str());
    const double y = std::atof(m[2].str().c_str());
    if (x + vpfsim::text_width(c, 12) > width || y > height) {
      return ::testing::AssertionFailure()
             << c << " at (" << x << ", " << y << ") outside " << width << " x " << height;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(CompareSvgTest, OneScenarioAndSixControllersFit) {
  const std::vector<std::string> ctl = {"vpf",     "vpf-reactive", "vpf-paper",
                                        "vpf-kt0", "apf",          "agv"};
  const std::string svg = vpfsim::compare_svg(pairs({"u_trap"}, ctl));
  EXPECT_TRUE(fits(svg, ctl));
  // it used to be 284 px wide, with the title clipped and 4 of 6 controllers shown
  EXPECT_GE(attr(svg, "width"), 500);
}

TEST(CompareSvgTest, ManyScenariosWidenItAndLongNamesFitTheirLabelsAndLegend) {
  const std::vector<std::string> sc = {"wall",       "dish",           "u_trap",
                                       "clutter",    "narrow_passage", "transfer_1",
                                       "transfer_2", "transfer_3",     "dynamic_obstacle"};
  const std::vector<std::string> ctl = {"vpf",     "vpf-reactive", "vpf-paper",
                                        "vpf-kt0", "apf",          "agv"};
  const std::string svg = vpfsim::compare_svg(pairs(sc, ctl));
  EXPECT_TRUE(fits(svg, ctl));
  EXPECT_GT(attr(svg, "width"), 9 * 6 * 14);
  const std::vector<std::string> long_names = {"a_controller_with_a_long_name", "b", "c_too"};
  EXPECT_TRUE(
      fits(vpfsim::compare_svg(pairs({"a_scenario_with_a_long_name"}, long_names)), long_names));
}

}  // namespace
}  // namespace vpf
