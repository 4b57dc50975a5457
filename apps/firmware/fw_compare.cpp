// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// fw_compare RECORD MCU_REPLIES HOST_REPLIES [--tol-v M] [--tol-omega R] [--min-ticks N]
///            [--insns-per-count K]
/// Compares, per tick, the firmware image's commands (QEMU) with the host float build's on the
/// same record (apps/firmware/fw_io.hpp): the largest |dv| and |domega| and the first tick where
/// the modes (or statuses) differ; then the host float replay against the recording run's
/// double commands (reported, not checked: what float costs); then the image's cost per tick
/// (SysTick counts x K instructions, K = 40 under `-icount shift=0` on mps2-an386) and stack.
/// Exit status 0 when the image matches within the tolerances, same modes, >= N ticks; else 1
/// (2: bad arguments or files).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <vpf/status.hpp>
#include <vpf/step_info.hpp>

#include "fw_io.hpp"

namespace {

constexpr double kInf = HUGE_VAL;

std::vector<unsigned char> slurp(const char* path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "fw_compare: cannot open %s\n", path);
    std::exit(2);
  }
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

struct Tick {
  vpf::fw::InputFrame in{};
};

std::vector<Tick> read_record(const std::vector<unsigned char>& b, std::uint32_t& kind) {
  std::vector<Tick> out;
  const std::size_t head = 8 + 12 + 4 * vpf::fw::kParamCount;
  if (b.size() < head || std::memcmp(b.data(), vpf::fw::kMagic, 8) != 0) {
    std::fprintf(stderr, "fw_compare: not a vpfctl record\n");
    std::exit(2);
  }
  kind = vpf::fw::load_u32(b.data() + 12);
  std::size_t at = head;
  while (at + 4 <= b.size() && vpf::fw::load_u32(b.data() + at) == vpf::fw::kTickMarker) {
    if (at + 4 * vpf::fw::kFrameWords > b.size()) {
      break;
    }
    std::uint32_t w[vpf::fw::kFrameWords];
    for (std::size_t k = 0; k < vpf::fw::kFrameWords; ++k) {
      w[k] = vpf::fw::load_u32(b.data() + at + 4 * k);
    }
    Tick t;
    vpf::fw::struct_from_words(t.in, w + 1);
    out.push_back(t);
    at += 4 * (vpf::fw::kFrameWords + 4 * static_cast<std::size_t>(t.in.count));
  }
  return out;
}

std::vector<vpf::fw::ReplyFrame> read_replies(const std::vector<unsigned char>& b) {
  std::vector<vpf::fw::ReplyFrame> out;
  const std::size_t n = 4 * vpf::fw::kReplyWords;
  for (std::size_t at = 0; at + n <= b.size(); at += n) {
    std::uint32_t w[vpf::fw::kReplyWords];
    for (std::size_t k = 0; k < vpf::fw::kReplyWords; ++k) {
      w[k] = vpf::fw::load_u32(b.data() + at + 4 * k);
    }
    if (w[0] != vpf::fw::kReplyMarker) {
      break;
    }
    vpf::fw::ReplyFrame f{};
    vpf::fw::struct_from_words(f, w + 1);
    out.push_back(f);
  }
  return out;
}

struct Diff {
  double dv = 0, domega = 0;
  long long dv_tick = -1, domega_tick = -1;
  long long mode_tick = -1, status_tick = -1;
  unsigned mode_a = 0, mode_b = 0;
};

template <class A, class B>
Diff diff(std::size_t n, A a, B b) {
  Diff d;
  for (std::size_t k = 0; k < n; ++k) {
    float va, wa, vb, wb;
    unsigned ma, mb, sa, sb;
    long long tick;
    a(k, va, wa, ma, sa, tick);
    b(k, vb, wb, mb, sb);
    const double dv = std::abs(static_cast<double>(va) - static_cast<double>(vb));
    const double dw = std::abs(static_cast<double>(wa) - static_cast<double>(wb));
    if (!(dv <= d.dv)) {  // a NaN counts as the largest difference
      d.dv = std::isnan(dv) ? kInf : dv;
      d.dv_tick = tick;
    }
    if (!(dw <= d.domega)) {
      d.domega = std::isnan(dw) ? kInf : dw;
      d.domega_tick = tick;
    }
    if (ma != mb && d.mode_tick < 0) {
      d.mode_tick = tick;
      d.mode_a = ma;
      d.mode_b = mb;
    }
    if (sa != sb && d.status_tick < 0) {
      d.status_tick = tick;
    }
  }
  return d;
}

const char* mode_name(unsigned m) {
  return vpf::to_string(static_cast<vpf::Mode>(m));
}

void print(const char* what, const Diff& d) {
  std::printf("%s: max |dv| %.3g m/s (tick %lld), max |domega| %.3g rad/s (tick %lld), ", what,
              d.dv, d.dv_tick, d.domega, d.domega_tick);
  if (d.mode_tick < 0) {
    std::printf("modes equal on every tick");
  } else {
    std::printf("modes first differ at tick %lld (%s vs %s)", d.mode_tick, mode_name(d.mode_a),
                mode_name(d.mode_b));
  }
  if (d.status_tick >= 0) {
    std::printf(", statuses first differ at tick %lld", d.status_tick);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: fw_compare RECORD MCU_REPLIES HOST_REPLIES [--tol-v M] [--tol-omega R] "
                 "[--min-ticks N] [--insns-per-count K]\n");
    return 2;
  }
  double tol_v = 1e-3, tol_omega = 1e-3, per_count = 40;
  long long min_ticks = 1;
  for (int k = 4; k + 1 < argc; k += 2) {
    const std::string opt = argv[k];
    const double value = std::strtod(argv[k + 1], nullptr);
    if (opt == "--tol-v") {
      tol_v = value;
    } else if (opt == "--tol-omega") {
      tol_omega = value;
    } else if (opt == "--min-ticks") {
      min_ticks = static_cast<long long>(value);
    } else if (opt == "--insns-per-count") {
      per_count = value;
    } else {
      std::fprintf(stderr, "fw_compare: unknown option %s\n", opt.c_str());
      return 2;
    }
  }
  std::uint32_t kind = 0;
  const std::vector<Tick> rec = read_record(slurp(argv[1]), kind);
  const auto mcu = read_replies(slurp(argv[2]));
  const auto host = read_replies(slurp(argv[3]));
  const std::size_t n = std::min({rec.size(), mcu.size(), host.size()});
  std::printf("%s, %zu ticks recorded, %zu from the image, %zu from the host float build\n",
              kind == vpf::fw::kKindGoal ? "goal controller" : "follower controller", rec.size(),
              mcu.size(), host.size());
  bool ok = rec.size() == mcu.size() && rec.size() == host.size() &&
            static_cast<long long>(n) >= min_ticks;
  for (std::size_t k = 0; k < n; ++k) {
    ok = ok && mcu[k].tick == rec[k].in.tick && host[k].tick == rec[k].in.tick;
  }
  const auto reply = [](const std::vector<vpf::fw::ReplyFrame>& r) {
    return [&r](std::size_t k, float& v, float& w, unsigned& m, unsigned& s) {
      v = r[k].v;
      w = r[k].omega;
      m = r[k].mode;
      s = r[k].status;
    };
  };
  const auto with_tick = [](auto f, const std::vector<vpf::fw::ReplyFrame>& r) {
    return [f, &r](std::size_t k, float& v, float& w, unsigned& m, unsigned& s, long long& t) {
      f(k, v, w, m, s);
      t = r[k].tick;
    };
  };
  const Diff fw = diff(n, with_tick(reply(mcu), mcu), reply(host));
  print("image vs host float", fw);
  const Diff dbl = diff(n, with_tick(reply(host), host),
                        [&rec](std::size_t k, float& v, float& w, unsigned& m, unsigned& s) {
                          v = rec[k].in.rec_v;
                          w = rec[k].in.rec_omega;
                          m = rec[k].in.rec_mode;
                          s = rec[k].in.rec_status;
                        });
  print("host float vs the run's double (reported only)", dbl);
  // cost of step() on the image, per tick
  double sum = 0, peak = 0;
  std::uint32_t stack = 0, rays = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double insns = per_count * static_cast<double>(mcu[k].timer_counts);
    sum += insns;
    peak = std::max(peak, insns);
    stack = std::max(stack, mcu[k].stack_bytes);
    rays = std::max(rays, rec[k].in.count);
  }
  std::printf(
      "image cost of step(), %u rays: mean %.0f, max %.0f instructions per tick "
      "(+-%.0f); stack of step() %u bytes\n",
      rays, n > 0 ? sum / static_cast<double>(n) : 0.0, peak, per_count, stack);
  const bool within =
      fw.dv <= tol_v && fw.domega <= tol_omega && fw.mode_tick < 0 && fw.status_tick < 0;
  std::printf("tolerance |dv| <= %g m/s, |domega| <= %g rad/s, same modes, >= %lld ticks: %s\n",
              tol_v, tol_omega, min_ticks, ok && within ? "PASS" : "FAIL");
  return ok && within ? 0 : 1;
}
