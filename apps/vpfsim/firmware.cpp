// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Firmware in the loop (issue #24): see firmware.hpp.

#include "firmware.hpp"

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fsutil.hpp"
#include "fw_io.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;  // NOLINT: POSIX, for posix_spawn

namespace vpfsim {

namespace {

void put(std::string& out, std::uint32_t w) {
  unsigned char b[4];
  vpf::fw::store_u32(b, w);
  out.append(reinterpret_cast<const char*>(b), 4);
}

void put_f(std::string& out, double x) {
  put(out, vpf::fw::u32_of(static_cast<float>(x)));
}

bool executable(const std::string& p) {
  return !p.empty() && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

void append_stream_header(std::string& out, const vpf::Params<double>& params, bool follower) {
  out.append(vpf::fw::kMagic, sizeof(vpf::fw::kMagic));
  put(out, vpf::fw::kVersion);
  put(out, follower ? vpf::fw::kKindFollower : vpf::fw::kKindGoal);
  put(out, vpf::fw::kParamCount);
  vpf::Params<double> p = params;
  vpf::fw::for_each_param(p, [&out](auto& field) {
    put(out, vpf::fw::u32_of(vpf::fw::param_to_f32(field)));
  });
}

void append_stream_frame(std::string& out, const vpf::sim::ControllerInput& in,
                         const vpf::sim::ControllerOutput* rec) {
  const auto& z = in.leader;
  const auto& scan = *in.scan;
  put(out, vpf::fw::kTickMarker);
  put(out, static_cast<std::uint32_t>(in.tick));
  put_f(out, in.time_s);
  put_f(out, in.dt_s);
  put_f(out, in.pose.x);
  put_f(out, in.pose.y);
  put_f(out, in.pose.theta);
  put_f(out, in.goal.x());
  put_f(out, in.goal.y());
  put(out, (z.visible ? 1u : 0u) | (z.has_heading ? 2u : 0u) | (z.oracle ? 4u : 0u));
  put(out, static_cast<std::uint32_t>(z.robot_id));
  put_f(out, z.range);
  put_f(out, z.bearing);
  put_f(out, z.relative_heading);
  put_f(out, z.oracle_pose.x);
  put_f(out, z.oracle_pose.y);
  put_f(out, z.oracle_pose.theta);
  put_f(out, z.oracle_v);
  put_f(out, z.oracle_omega);
  put_f(out, in.slot.range);
  put_f(out, in.slot.bearing);
  put(out, static_cast<std::uint32_t>(scan.count));
  put(out, scan.full_circle ? 1u : 0u);
  put_f(out, scan.range_max);
  put_f(out, rec != nullptr ? rec->cmd.v : 0.0);
  put_f(out, rec != nullptr ? rec->cmd.omega : 0.0);
  put(out, rec != nullptr ? static_cast<std::uint32_t>(rec->status) : 0u);
  put(out, rec != nullptr ? static_cast<std::uint32_t>(rec->mode) : 0u);
  for (int k = 0; k < scan.count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    put_f(out, scan.angle[i]);
    put_f(out, scan.range[i]);
    put(out, static_cast<std::uint32_t>(scan.hit[i]));
    put(out, static_cast<std::uint32_t>(scan.robot_id[i]));
  }
}

void RecordTap::record(const vpf::sim::ControllerInput& in, const vpf::sim::ControllerOutput& out) {
  if (ticks_ == 0) {
    append_stream_header(data_, *in.params, in.follower);
  }
  append_stream_frame(data_, in, &out);
  ++ticks_;
}

void RecordTap::commit(const std::string& path) {
  std::string all = data_;
  put(all, vpf::fw::kEndMarker);
  atomic_write(path, all);
}

std::string default_firmware_image() {
#ifdef VPF_FIRMWARE_IMAGE
  return VPF_FIRMWARE_IMAGE;
#else
  return "";
#endif
}

std::string find_qemu() {
  const char* env = std::getenv("VPF_QEMU");
  if (env != nullptr && *env != '\0') {
    return executable(env) ? std::string(env) : std::string();
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, colon - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/qemu-system-arm";
    if (executable(candidate)) {
      return candidate;
    }
    start = colon + 1;
  }
  return "";
}

FirmwareTap::FirmwareTap(std::string qemu, std::string image)
    : qemu_(std::move(qemu)), image_(std::move(image)) {}

FirmwareTap::~FirmwareTap() {
  if (to_fw_ >= 0) {
    std::string end;
    put(end, vpf::fw::kEndMarker);
    (void)!::write(to_fw_, end.data(), end.size());
  }
  if (pid_ > 0) {
    // the image exits at the end marker; a hung one is killed after 5 s
    int status = 0;
    bool reaped = false;
    for (int k = 0; k < 500 && !reaped; ++k) {
      reaped = ::waitpid(pid_, &status, WNOHANG) == pid_;
      if (!reaped) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    if (!reaped) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
  }
  for (int fd : {to_fw_, from_fw_}) {
    if (fd >= 0) {
      ::close(fd);
    }
  }
  if (!dir_.empty()) {
    for (const char* f : {"/in", "/out", "/qemu.log"}) {
      ::unlink((dir_ + f).c_str());
    }
    ::rmdir(dir_.c_str());
  }
}

void FirmwareTap::died(const std::string& what) {
  std::string log;
  if (auto text = read_file(dir_ + "/qemu.log")) {
    log = *text;
  }
  throw std::runtime_error("firmware in the loop: " + what + " (" + qemu_ + " -kernel " + image_ +
                           ")" + (log.empty() ? std::string() : ": " + log));
}

void FirmwareTap::start() {
  started_ = true;
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/vpf-fw-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr) {
    throw std::runtime_error("firmware in the loop: cannot create " + templ + ": " +
                             errno_text(errno));
  }
  dir_ = buf.data();
  if (dir_.find(' ') != std::string::npos) {
    throw std::runtime_error("firmware in the loop: the temporary directory " + dir_ +
                             " has a space (semihosting's command line splits on spaces)");
  }
  const std::string in = dir_ + "/in", out = dir_ + "/out", log = dir_ + "/qemu.log";
  if (::mkfifo(in.c_str(), 0600) != 0 || ::mkfifo(out.c_str(), 0600) != 0) {
    throw std::runtime_error("firmware in the loop: mkfifo in " + dir_ + ": " + errno_text(errno));
  }
  // both ends read-write: opening never blocks on the other side, and a dead QEMU shows as a
  // reaped child while we poll for its answer
  to_fw_ = ::open(in.c_str(), O_RDWR | O_CLOEXEC);
  from_fw_ = ::open(out.c_str(), O_RDWR | O_CLOEXEC);
  if (to_fw_ < 0 || from_fw_ < 0) {
    throw std::runtime_error("firmware in the loop: cannot open the FIFOs in " + dir_);
  }
  const std::string append = in + " " + out;
  std::vector<std::string> args = {qemu_,
                                   "-M",
                                   "mps2-an386",
                                   "-nographic",
                                   "-monitor",
                                   "none",
                                   "-serial",
                                   "none",
                                   "-semihosting-config",
                                   "enable=on,target=native",
                                   "-icount",
                                   "shift=0",
                                   "-kernel",
                                   image_,
                                   "-append",
                                   append};
  // qemu_ is a path (or a name looked up in PATH): spawn_logged takes either
  const int rc = spawn_logged(args, log, false, pid_);
  if (rc != 0) {
    pid_ = -1;
    died("cannot start: " + errno_text(rc));
  }
}

void FirmwareTap::send(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(to_fw_, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) {
      continue;
    }
    if (w <= 0) {
      died("cannot write to the image: " + errno_text(errno));
    }
    done += static_cast<std::size_t>(w);
  }
}

void FirmwareTap::replace(const vpf::sim::ControllerInput& in, vpf::sim::ControllerOutput& out) {
  std::string bytes;
  if (!started_) {
    start();
    append_stream_header(bytes, *in.params, in.follower);
  }
  append_stream_frame(bytes, in, nullptr);
  send(bytes);
  unsigned char reply[4 * vpf::fw::kReplyWords];
  std::size_t got = 0;
  // a tick takes the image well under a second; 60 s without an answer is a hang
  for (int waited_ms = 0; got < sizeof(reply);) {
    pollfd p{from_fw_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready > 0) {
      const ssize_t r = ::read(from_fw_, reply + got, sizeof(reply) - got);
      if (r > 0) {
        got += static_cast<std::size_t>(r);
      } else if (r < 0 && errno != EINTR && errno != EAGAIN) {
        died("cannot read from the image: " + errno_text(errno));
      }
      continue;
    }
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      died("QEMU exited (status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
           ") at tick " + std::to_string(in.tick));
    }
    waited_ms += 100;
    if (waited_ms > 60000) {
      died("no answer for 60 s at tick " + std::to_string(in.tick));
    }
  }
  std::uint32_t w[vpf::fw::kReplyWords];
  for (std::size_t k = 0; k < vpf::fw::kReplyWords; ++k) {
    w[k] = vpf::fw::load_u32(reply + 4 * k);
  }
  vpf::fw::ReplyFrame f{};
  vpf::fw::struct_from_words(f, w + 1);
  if (w[0] != vpf::fw::kReplyMarker || f.tick != static_cast<std::uint32_t>(in.tick)) {
    died("an answer out of turn at tick " + std::to_string(in.tick));
  }
  out.cmd.v = static_cast<double>(f.v);
  out.cmd.omega = static_cast<double>(f.omega);
  out.status = static_cast<vpf::Status>(f.status);
  out.mode = static_cast<vpf::Mode>(f.mode);
  out.circulation_failed = f.circulation_failed != 0;
  out.circulation_episodes = f.circulation_episodes;
}

}  // namespace vpfsim
