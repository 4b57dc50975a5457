// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Firmware in the loop (issue #24), vpfsim's side without QEMU: --record-controller writes
// every tick the robot was controlled (header, frames, end marker of apps/firmware/fw_io.hpp) with
// the recording run's commands, and the --firmware/--record-* mistakes are usage errors that
// write nothing. The QEMU runs are the firmware.* tests (label firmware).

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fw_io.hpp"
#include "vpfsim_process.hpp"

namespace vpf {
namespace {

using namespace e2e;  // NOLINT(google-build-using-namespace): the helpers of every test here

std::uint32_t word_at(const std::string& b, std::size_t at) {
  return fw::load_u32(reinterpret_cast<const unsigned char*>(b.data() + at));
}

TEST_F(VpfsimE2E, RecordControllerWritesEveryTickTheRobotWasControlled) {
  const Result r = run({"--scenario", "narrow_passage", "--seeds", "0", "--record-controller", "L",
                        "--record-out", "L.vpfctl", "--out", "a", "--quiet"},
                       dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string b = slurp(dir_ / "L.vpfctl");
  ASSERT_GT(b.size(), 8U + 12U + 4U * fw::kParamCount);
  EXPECT_EQ(b.substr(0, 8), std::string(fw::kMagic, 8));
  EXPECT_EQ(word_at(b, 8), fw::kVersion);
  EXPECT_EQ(word_at(b, 12), fw::kKindGoal);
  EXPECT_EQ(word_at(b, 16), fw::kParamCount);
  // the leader's v_max (third parameter) as the run used it
  EXPECT_EQ(fw::f32_of(word_at(b, 20 + 4 * 2)), 0.4f);
  std::size_t at = 20 + 4 * fw::kParamCount;
  std::vector<fw::InputFrame> frames;
  while (word_at(b, at) == fw::kTickMarker) {
    std::uint32_t w[fw::kFrameWords];
    for (std::size_t k = 0; k < fw::kFrameWords; ++k) {
      w[k] = word_at(b, at + 4 * k);
    }
    fw::InputFrame f{};
    fw::struct_from_words(f, w + 1);
    frames.push_back(f);
    at += 4 * (fw::kFrameWords + 4 * std::size_t{f.count});
  }
  EXPECT_EQ(word_at(b, at), fw::kEndMarker);
  EXPECT_EQ(at + 4, b.size());
  // robots.csv: L succeeded at time_s; it was controlled on ticks 0 .. time_s / 0.1
  std::string time_s;
  for (const auto& l : lines_of(slurp(dir_ / "a" / "robots.csv"))) {
    const auto f = fields_of(l);
    if (f.size() > 5 && f[2] == "L") {
      EXPECT_EQ(f[4], "success");
      time_s = f[5];
    }
  }
  ASSERT_FALSE(time_s.empty());
  const auto ticks = static_cast<std::size_t>(std::stod(time_s) * 10 + 0.5) + 1;
  ASSERT_EQ(frames.size(), ticks);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].tick, k);
    EXPECT_EQ(frames[k].count, 360U);  // narrow_passage's laser
  }
  EXPECT_FLOAT_EQ(frames.front().goal_x, 6.8f);
  EXPECT_FLOAT_EQ(frames.front().dt, 0.1f);
  EXPECT_EQ(frames.back().rec_status, static_cast<std::uint32_t>(vpf::Status::kDelivered));
  EXPECT_GT(frames[20].rec_v, 0.1f);  // under way
}

TEST_F(VpfsimE2E, FirmwareAndRecordMistakesAreUsageErrorsThatWriteNothing) {
  const std::vector<std::string> base = {"--scenario", "narrow_passage", "--seeds", "0", "--out",
                                         "x",          "--quiet"};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--record-controller", "L"}, "--record-out"},
      {{"--record-controller", "Q", "--record-out", "r"}, "no such robot"},
      {{"--record-controller", "L", "--record-out", "r", "--firmware", "L"}, "exclude"},
      {{"--firmware", "F1"}, "only a goal seeker"},
      {{"--firmware", "L", "--firmware-image", "/nonexistent.elf"}, "no firmware image"},
      {{"--firmware-image", "fw.elf"}, "needs --firmware"},
      {{"--firmware", "L", "--set", "sensor.rays=720"}, "the image's scan holds 360"},
  };
  for (const auto& [extra, message] : cases) {
    const Result r = run(cat(base, extra), dir_);
    EXPECT_EQ(r.status, 2) << extra[0] << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  const Result two = run({"--scenario", "narrow_passage", "--seeds", "0:2", "--record-controller",
                          "L", "--record-out", "r", "--out", "x", "--quiet"},
                         dir_);
  EXPECT_EQ(two.status, 2);
  EXPECT_NE(two.err.find("one seed"), std::string::npos) << two.err;
  const Result no_qemu = run(cat(base, {"--firmware", "L"}), dir_, {{"VPF_QEMU", "/nonexistent"}});
  EXPECT_EQ(no_qemu.status, 2);
  EXPECT_NE(no_qemu.err.find("qemu-system-arm not found"), std::string::npos) << no_qemu.err;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

}  // namespace
}  // namespace vpf
