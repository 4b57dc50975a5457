// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// zstd compression of a run's trajectory files (trajectories/seed_NNNNNN.csv.zst; issue #21),
/// on Debian's libzstd: a streaming writer with fixed parameters, so that the same text gives
/// the same bytes, and a reader for any file that may be compressed.

#include <memory>
#include <string>
#include <string_view>

namespace vpf::sim {

/// The compression level every writer uses. Fixed, like the rest of the parameters (one
/// thread, a checksum, no dictionary, no pledged size), so that the frame depends only on the
/// text and the libzstd version: byte-identical output whatever --jobs. 1 rather than zstd's
/// default 3: on trajectory CSV (17-digit doubles) it is both smaller and twice as fast
/// (warehouse_1000, 300 ticks, 42.6 MB: 16.0 MB in 0.4 s against 17.7 MB in 0.8 s, zstd 1.5.4).
inline constexpr int kZstdLevel = 1;

/// A standard zstd frame (readable by `zstd -d`, pandas compression="zstd"), written in pieces.
/// Input is gathered into blocks of a fixed size before it is compressed, so the output does
/// not depend on how the text was cut into write() calls either.
class ZstdWriter {
 public:
  ZstdWriter();
  ~ZstdWriter();
  ZstdWriter(const ZstdWriter&) = delete;
  ZstdWriter& operator=(const ZstdWriter&) = delete;

  /// Takes `text`; appends to `out` whatever compressed bytes are ready (often none).
  void write(std::string_view text, std::string& out);

  /// Ends the frame: appends the rest to `out`. No write() after it.
  void finish(std::string& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when `bytes` begin with the zstd frame magic number (28 b5 2f fd).
bool is_zstd(std::string_view bytes);

/// The decompressed text of one or more concatenated zstd frames. Throws std::runtime_error
/// "`what`: ..." for a corrupt or truncated frame.
std::string zstd_decompress(std::string_view frame, const std::string& what);

/// The whole file at `path`, decompressed when it is a zstd frame (whatever its name). Throws
/// std::runtime_error "path:0: cannot open file" or the decompressor's error.
std::string read_maybe_compressed(const std::string& path);

}  // namespace vpf::sim
