// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The "did you mean" helper of vpf/sim/suggest.hpp: the distance, and what is near enough.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/suggest.hpp>

namespace vpf::sim {
namespace {

TEST(SuggestTest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0U);
  EXPECT_EQ(edit_distance("abc", ""), 3U);
  EXPECT_EQ(edit_distance("kt", "k_t"), 1U);
  EXPECT_EQ(edit_distance("scenaro", "scenario"), 1U);
  EXPECT_EQ(edit_distance("contorller", "controller"), 1U);  // a swap is one edit
  EXPECT_EQ(edit_distance("wrold", "world"), 1U);
  EXPECT_EQ(edit_distance("Vpf", "vpf"), 0U);  // case-insensitive
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
}

TEST(SuggestTest, OnlyNearCandidatesAreSuggested) {
  const std::vector<std::string> keys = {"noise_sigma", "noise_bias", "rays", "range_max"};
  EXPECT_EQ(closest_match("noise_sigam", keys), "noise_sigma");
  EXPECT_EQ(closest_match("rayz", keys), "rays");
  EXPECT_EQ(closest_match("zzzzzz", keys), std::nullopt);
  EXPECT_EQ(closest_match("rays", keys), std::nullopt);  // the word itself is not a suggestion
  EXPECT_EQ(closest_match("--scen", {"--scenario", "--seeds"}), "--scenario");  // a prefix
  EXPECT_EQ(did_you_mean("lst", {"list", "show"}), "; did you mean 'list'?");
  EXPECT_EQ(did_you_mean("papre", {"all", "paper"}, "\""), "; did you mean \"paper\"?");
  EXPECT_EQ(did_you_mean("x", {"list"}), "");
}

}  // namespace
}  // namespace vpf::sim
