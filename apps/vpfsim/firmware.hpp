// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Firmware in the loop (issue #24), vpfsim's side: the controller record ("vpfctl" stream,
/// apps/firmware/fw_io.hpp) written from a ControllerTap (--record-controller NAME --record-out
/// FILE) and a tap whose commands come from the Cortex-M4F image running under QEMU (--firmware
/// NAME): one qemu-system-arm process per seed, fed one input frame per tick through a FIFO and
/// answering with one reply frame through another (semihosting opens both as host files).

#include <string>

#include <vpf/sim/controller_tap.hpp>

#include <sys/types.h>

namespace vpfsim {

/// The stream header for a controller with `params` (a follower's or a goal seeker's).
void append_stream_header(std::string& out, const vpf::Params<double>& params, bool follower);

/// One input frame; `rec` (the recording run's output) goes in its rec_* words, or zeros.
void append_stream_frame(std::string& out, const vpf::sim::ControllerInput& in,
                         const vpf::sim::ControllerOutput* rec);

/// Records every tick of one robot's controller; commit() writes the file atomically.
class RecordTap : public vpf::sim::ControllerTap {
 public:
  void record(const vpf::sim::ControllerInput& in, const vpf::sim::ControllerOutput& out) override;
  /// The stream (header, frames, end marker) to `path`, replacing it atomically. Throws IoError.
  void commit(const std::string& path);

  long long ticks() const { return ticks_; }

 private:
  std::string data_;
  long long ticks_ = 0;
};

/// The image and emulator vpfsim uses: --firmware-image, else the one built beside vpfsim
/// (VPF_FIRMWARE_IMAGE, set by CMake when arm-none-eabi-g++ was found); qemu-system-arm from
/// PATH (or $VPF_QEMU). Empty strings when not found.
std::string default_firmware_image();
std::string find_qemu();

/// Drives the tapped goal seeker from the image: replace() sends the tick, waits for the reply.
/// Throws std::runtime_error when QEMU cannot start, dies, or answers out of turn.
class FirmwareTap : public vpf::sim::ControllerTap {
 public:
  FirmwareTap(std::string qemu, std::string image);
  ~FirmwareTap() override;
  FirmwareTap(const FirmwareTap&) = delete;
  FirmwareTap& operator=(const FirmwareTap&) = delete;

  bool replaces() const override { return true; }

  void replace(const vpf::sim::ControllerInput& in, vpf::sim::ControllerOutput& out) override;

 private:
  void start();
  void send(const std::string& bytes);
  [[noreturn]] void died(const std::string& what);
  std::string qemu_, image_, dir_;
  pid_t pid_ = -1;
  int to_fw_ = -1, from_fw_ = -1;
  bool started_ = false;
};

}  // namespace vpfsim
