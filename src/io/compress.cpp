// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// ZstdWriter and the zstd reader of vpf/sim/compress.hpp, on libzstd's streaming API.

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <vpf/sim/compress.hpp>

#include <zstd.h>

namespace vpf::sim {

namespace {

[[noreturn]] void zstd_fail(const std::string& what, std::size_t code) {
  throw std::runtime_error(what + ": zstd: " + ZSTD_getErrorName(code));
}

void check(std::size_t code, const char* what) {
  if (ZSTD_isError(code) != 0) {
    zstd_fail(what, code);
  }
}

}  // namespace

struct ZstdWriter::Impl {
  ZSTD_CCtx* cctx = nullptr;
  std::string in;     // gathered input, compressed a block at a time
  std::string chunk;  // ZSTD_CStreamOutSize() bytes of output room
  std::size_t block = 0;

  Impl() : cctx(ZSTD_createCCtx()), block(ZSTD_CStreamInSize()) {
    if (cctx == nullptr) {
      throw std::runtime_error("zstd: cannot create a compression context");
    }
    check(ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, kZstdLevel), "zstd level");
    check(ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 1), "zstd checksum");
    check(ZSTD_CCtx_setParameter(cctx, ZSTD_c_nbWorkers, 0), "zstd threads");
    chunk.resize(ZSTD_CStreamOutSize());
    in.reserve(block);
  }

  ~Impl() { ZSTD_freeCCtx(cctx); }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // compresses all of `in` with `mode`, appending the output to `out`
  void run(ZSTD_EndDirective mode, std::string& out) {
    ZSTD_inBuffer src{in.data(), in.size(), 0};
    while (true) {
      ZSTD_outBuffer dst{chunk.data(), chunk.size(), 0};
      const std::size_t left = ZSTD_compressStream2(cctx, &dst, &src, mode);
      check(left, "zstd compression");
      out.append(chunk.data(), dst.pos);
      const bool done = mode == ZSTD_e_end ? left == 0 : src.pos == src.size;
      if (done) {
        break;
      }
    }
    in.clear();
  }
};

ZstdWriter::ZstdWriter() : impl_(std::make_unique<Impl>()) {}

ZstdWriter::~ZstdWriter() = default;

void ZstdWriter::write(std::string_view text, std::string& out) {
  // fill fixed-size blocks, so the calls ZSTD sees depend on the text only
  while (!text.empty()) {
    const std::size_t take = std::min(text.size(), impl_->block - impl_->in.size());
    impl_->in.append(text.substr(0, take));
    text.remove_prefix(take);
    if (impl_->in.size() == impl_->block) {
      impl_->run(ZSTD_e_continue, out);
    }
  }
}

void ZstdWriter::finish(std::string& out) {
  impl_->run(ZSTD_e_end, out);
}

bool is_zstd(std::string_view bytes) {
  return bytes.size() >= 4 && static_cast<unsigned char>(bytes[0]) == 0x28 &&
         static_cast<unsigned char>(bytes[1]) == 0xb5 &&
         static_cast<unsigned char>(bytes[2]) == 0x2f &&
         static_cast<unsigned char>(bytes[3]) == 0xfd;
}

std::string zstd_decompress(std::string_view frame, const std::string& what) {
  std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> dctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
  if (!dctx) {
    throw std::runtime_error(what + ": zstd: cannot create a decompression context");
  }
  std::string out;
  std::string chunk(ZSTD_DStreamOutSize(), '\0');
  ZSTD_inBuffer src{frame.data(), frame.size(), 0};
  std::size_t last = 0;
  while (src.pos < src.size) {
    ZSTD_outBuffer dst{chunk.data(), chunk.size(), 0};
    last = ZSTD_decompressStream(dctx.get(), &dst, &src);
    if (ZSTD_isError(last) != 0) {
      zstd_fail(what, last);
    }
    out.append(chunk.data(), dst.pos);
  }
  // the decoder may still hold output after the input ends
  while (last != 0) {
    ZSTD_outBuffer dst{chunk.data(), chunk.size(), 0};
    last = ZSTD_decompressStream(dctx.get(), &dst, &src);
    if (ZSTD_isError(last) != 0) {
      zstd_fail(what, last);
    }
    if (dst.pos == 0 && last != 0) {
      throw std::runtime_error(what + ": zstd: truncated frame");
    }
    out.append(chunk.data(), dst.pos);
  }
  return out;
}

std::string read_maybe_compressed(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ":0: cannot open file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  return is_zstd(all) ? zstd_decompress(all, path) : all;
}

}  // namespace vpf::sim
