// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The zstd writer and reader of vpf/sim/compress.hpp (vpfsim --compress zstd; issue #21).

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <vpf/sim/compress.hpp>

namespace vpf::sim {
namespace {

std::string sample_text() {
  std::string text = "time_s,robot,x_m\n";
  for (int i = 0; i < 40000; ++i) {
    text += std::to_string(i / 10) + "." + std::to_string(i % 10) + "," + std::to_string(i % 7) +
            "," + std::to_string(0.001 * i * i) + "\n";
  }
  return text;
}

std::string compress(const std::string& text, std::size_t piece, std::mt19937* cuts) {
  ZstdWriter w;
  std::string out;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n =
        cuts != nullptr ? std::uniform_int_distribution<std::size_t>(0, 3 * piece)(*cuts) : piece;
    w.write(std::string_view(text).substr(at, n), out);
    at += n;
  }
  w.finish(out);
  return out;
}

TEST(CompressTest, TheFrameDependsOnTheTextOnlyAndRoundTrips) {
  const std::string text = sample_text();
  const std::string whole = compress(text, text.size(), nullptr);
  std::mt19937 rng(7);
  EXPECT_EQ(compress(text, 140, nullptr), whole);
  EXPECT_EQ(compress(text, 1, nullptr), whole);
  EXPECT_EQ(compress(text, 200000, &rng), whole);
  EXPECT_TRUE(is_zstd(whole));
  EXPECT_LT(whole.size(), text.size() / 2);
  EXPECT_EQ(zstd_decompress(whole, "x"), text);
  // an empty text is an empty frame, not an empty file
  const std::string none = compress("", 1, nullptr);
  EXPECT_TRUE(is_zstd(none));
  EXPECT_EQ(zstd_decompress(none, "x"), "");
}

TEST(CompressTest, ACorruptOrTruncatedFrameIsAnError) {
  const std::string whole = compress(sample_text(), 4096, nullptr);
  EXPECT_THROW((void)zstd_decompress(whole.substr(0, whole.size() / 2), "half"),
               std::runtime_error);
  std::string flipped = whole;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x55);
  EXPECT_THROW((void)zstd_decompress(flipped, "flipped"), std::runtime_error);
  try {
    (void)zstd_decompress(whole.substr(0, 20), "trajectories/seed_000001.csv.zst");
    ADD_FAILURE() << "a truncated frame was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("trajectories/seed_000001.csv.zst: zstd: ", 0), 0U)
        << e.what();
  }
}

TEST(CompressTest, ReadMaybeCompressedTakesEitherKind) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string text = sample_text();
  const std::string plain = (dir / "vpf_compress_test.csv").string();
  const std::string packed = (dir / "vpf_compress_test.csv.zst").string();
  std::ofstream(plain, std::ios::binary) << text;
  std::ofstream(packed, std::ios::binary) << compress(text, 999, nullptr);
  EXPECT_EQ(read_maybe_compressed(plain), text);
  EXPECT_EQ(read_maybe_compressed(packed), text);
  std::remove(plain.c_str());
  std::remove(packed.c_str());
  EXPECT_THROW((void)read_maybe_compressed(plain), std::runtime_error);
}

}  // namespace
}  // namespace vpf::sim
