// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
// Turns fuzzer bytes into typed values; past the end everything reads as zero.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace vpf::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <class T>
  T take() {
    T v{};
    const std::size_t n = sizeof(T) <= size_ - pos_ ? sizeof(T) : size_ - pos_;
    std::memcpy(&v, data_ + pos_, n);
    pos_ += n;
    return v;
  }

  std::uint8_t byte() { return take<std::uint8_t>(); }

  bool empty() const { return pos_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Aborts (a finding) unless the command is finite and within the limits, or a stop.
template <class Cmd, class P>
void check(const Cmd& c, bool usable, const P& p) {
  if (!(c.v == c.v) || !(c.omega == c.omega)) {
    std::abort();
  }
  if (!usable && (c.v != 0 || c.omega != 0)) {
    std::abort();
  }
  if (usable &&
      (c.v > p.v_max || c.v < -p.v_max || c.omega > p.omega_max || c.omega < -p.omega_max)) {
    std::abort();
  }
}

}  // namespace vpf::fuzz
