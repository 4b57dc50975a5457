// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The batch runner: a pool of forked worker processes (one seed per child, J at a time),
/// durable per-seed outputs, resume, and the final summary/robots/manifest files.
///
/// Why processes: Box2D 2.4 has mutable globals and a dependency may abort; a child that dies
/// costs only its seed, which the parent records as `crashed` with the signal. Children die
/// with the parent (PR_SET_PDEATHSIG + a getppid check), so nothing keeps writing after a
/// `kill -9`. Outputs depend only on the seed: never on --jobs, the shard or the schedule.
///
/// Test hooks (environment, for tests/app only): VPFSIM_TEST_CRASH_SEED=N[,M...] makes the
/// worker of those seeds raise SIGSEGV before running; VPFSIM_TEST_SEED_DELAY_MS=D makes every
/// worker sleep D ms after its trajectory and before its record (to kill runs mid-way).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <vpf/sim/compress.hpp>
#include <vpf/sim/run.hpp>

#include "fsutil.hpp"
#include "identity.hpp"
#include "json.hpp"
#include "manifest.hpp"
#include "records.hpp"
#include "run_dir.hpp"
#include "run_plan.hpp"
#include "seeds.hpp"

#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace vpfsim {

/// Runs one seed (the real one calls vpf::sim::run_seed; tests may pass a fake). `on_sample` is
/// set when the run writes trajectories: the samples stream through it to the file as the seed
/// runs. Samples left in SeedResult::trajectory (a fake that ignores the sink) are written too.
using SeedFn =
    std::function<vpf::sim::SeedResult(std::uint64_t seed, const vpf::sim::SampleSink& on_sample)>;

/// Simulated time of each worker's seed and the robots it has delivered so far, in memory
/// shared with the forked workers (one pair of slots per worker, -1 while it has no seed):
/// what the progress line shows of the seeds in flight.
class SimClocks {
 public:
  explicit SimClocks(std::size_t slots) {
    void* p = slots == 0 ? MAP_FAILED
                         : ::mmap(nullptr, 2 * slots * sizeof(std::atomic<double>),
                                  PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) {
      return;  // no clocks: the line shows no simulated time
    }
    slots_ = static_cast<std::atomic<double>*>(p);
    n_ = slots;
    for (std::size_t i = 0; i < 2 * n_; ++i) {
      new (&slots_[i]) std::atomic<double>(-1.0);
    }
  }

  SimClocks(const SimClocks&) = delete;
  SimClocks& operator=(const SimClocks&) = delete;

  ~SimClocks() {
    if (slots_ != nullptr) {
      ::munmap(slots_, 2 * n_ * sizeof(std::atomic<double>));
    }
  }

  /// The clock of worker slot `i`, or nullptr.
  [[nodiscard]] std::atomic<double>* slot(std::size_t i) const {
    return i < n_ ? &slots_[i] : nullptr;
  }

  /// The count of robots delivered by worker slot `i`'s seed, or nullptr.
  [[nodiscard]] std::atomic<double>* delivered(std::size_t i) const {
    return i < n_ ? &slots_[n_ + i] : nullptr;
  }

 private:
  std::atomic<double>* slots_ = nullptr;
  std::size_t n_ = 0;
};

/// Progress on stderr (issue #26). kBar (a terminal): one line redrawn about every 0.5 s with
/// the seeds done of all, the simulated time of the seeds in flight, the elapsed time and an
/// ETA; kLines (a pipe or a file): one plain line per finished seed; kOff (--quiet): nothing.
class Progress {
 public:
  enum class Mode { kOff, kLines, kBar };

  /// `label` goes before the line ("pair 3/12 wall/vpf: " in compare; "" for a run).
  Progress(Mode mode, std::size_t total, std::size_t already, double t_max_s,
           std::string label = {})
      : mode_(mode)
      , label_(std::move(label))
      , total_(total)
      , done_(already)
      , already_(already)
      , t_max_s_(t_max_s)
      , start_(std::chrono::steady_clock::now()) {
    draw({});
  }

  /// Whether the line is redrawn while seeds run (the pool then polls instead of blocking).
  [[nodiscard]] bool redraws() const { return mode_ == Mode::kBar; }

  /// Scenarios of this many robots or more also show the robots delivered in each seed in
  /// flight (a 1,000-robot seed runs for minutes).
  static constexpr std::size_t kManyRobots = 20;

  /// Shows "N/M delivered" for each seed in flight when `robots` >= kManyRobots.
  void count_deliveries(std::size_t robots) { robots_ = robots >= kManyRobots ? robots : 0; }

  /// Redraws the line when 0.5 s have passed since it was last drawn (`delivered`: robots
  /// delivered in each seed in flight, parallel to in_flight_s, or empty).
  void tick(const std::vector<double>& in_flight_s, const std::vector<double>& delivered = {}) {
    if (mode_ == Mode::kBar &&
        std::chrono::steady_clock::now() - drawn_ >= std::chrono::milliseconds(500)) {
      delivered_ = delivered;
      draw(in_flight_s);
    }
  }

  /// One more seed finished (`outcome` of seed `seed`).
  void advance(int crashed_so_far, std::uint64_t seed, const std::string& outcome,
               const std::vector<double>& in_flight_s) {
    ++done_;
    crashed_ = crashed_so_far;
    if (mode_ == Mode::kLines) {
      std::fprintf(stderr, "vpfsim: %s%zu/%zu seeds done (seed %llu: %s), %s\n", label_.c_str(),
                   done_, total_, static_cast<unsigned long long>(seed), outcome.c_str(),
                   times({}).c_str());
      std::fflush(stderr);
    }
    draw(in_flight_s);
  }

  void finish() {
    if (mode_ == Mode::kBar) {
      std::fputs("\r\033[K", stderr);
      std::fflush(stderr);
    }
  }

 private:
  /// "12 s elapsed, ETA 30 s": the ETA counts a seed in flight by its simulated fraction.
  [[nodiscard]] std::string times(const std::vector<double>& in_flight_s) const {
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double units = static_cast<double>(done_ - already_);
    for (const double t : in_flight_s) {
      units += t_max_s_ > 0 && t > 0 ? std::min(1.0, t / t_max_s_) : 0.0;  // -1: not started
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.0f s elapsed", el);
    std::string out = buf;
    if (units > 0 && done_ < total_) {
      const double left = static_cast<double>(total_ - already_) - units;
      std::snprintf(buf, sizeof buf, ", ETA %.0f s", el / units * std::max(0.0, left));
      out += buf;
    }
    return out;
  }

  void draw(const std::vector<double>& in_flight_s) {
    if (mode_ != Mode::kBar) {
      return;
    }
    drawn_ = std::chrono::steady_clock::now();
    const int width = 20;
    const double frac =
        total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
    std::string bar(static_cast<std::size_t>(frac * width), '#');
    bar.resize(static_cast<std::size_t>(width), '.');
    std::string line = "\r\033[K" + label_ + "[" + bar + "] " + std::to_string(done_) + "/" +
                       std::to_string(total_) + " seeds";
    // "running at 12.3, 45.6 s simulated", and for many robots
    // "running at 12.3 s simulated, 8/1000 delivered; 45.6 s simulated, 20/1000 delivered"
    std::string flight;
    const bool deliveries = robots_ > 0 && delivered_.size() == in_flight_s.size();
    for (std::size_t i = 0; i < in_flight_s.size(); ++i) {
      const double t = in_flight_s[i];
      if (t >= 0 && flight.size() < 90) {
        char buf[96];
        if (deliveries) {
          std::snprintf(buf, sizeof buf, "%s%.1f s simulated, %.0f/%zu delivered",
                        flight.empty() ? "" : "; ", t, std::max(0.0, delivered_[i]), robots_);
        } else {
          std::snprintf(buf, sizeof buf, "%s%.1f", flight.empty() ? "" : ", ", t);
        }
        flight += buf;
      }
    }
    if (!flight.empty()) {
      line += "  running at " + flight + (deliveries ? "" : " s simulated");
    }
    line += "  " + times(in_flight_s);
    if (crashed_ > 0) {
      line += "  " + std::to_string(crashed_) + " crashed";
    }
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
  }

  Mode mode_;
  std::string label_;
  std::size_t total_, done_, already_;
  double t_max_s_;
  int crashed_ = 0;
  std::size_t robots_ = 0;         ///< > 0: show the deliveries of the seeds in flight
  std::vector<double> delivered_;  ///< of the seeds in flight, at the last tick
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point drawn_{};
};

namespace detail {

// set by the SIGINT/TERM/HUP handler: a signal handler can only talk through a global
inline volatile std::sig_atomic_t g_stop_signal =
    0;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables)

/// Worker exit statuses: an exception escaped run_seed (the seed is `crashed`, reason
/// `exception`), or the worker could not write its files (the run stops with exit status 1).
inline constexpr int kWorkerExceptionExit = 70;
inline constexpr int kWorkerIoExit = 71;

inline void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

inline bool env_seed_listed(const char* var, std::uint64_t seed) {
  const char* v = std::getenv(var);
  if (v == nullptr || *v == '\0') {
    return false;
  }
  try {
    const auto seeds = parse_seed_spec(v);
    return std::binary_search(seeds.begin(), seeds.end(), seed);
  } catch (const UsageError&) {
    return false;
  }
}

/// trajectories/seed_NNNNNN.csv[.zst] as the seed streams it: an AtomicFile of the text, or
/// of its zstd frame with --compress zstd, and the SHA-256 of the bytes on disk (what the
/// record names, and what --resume and merge check).
class TrajectoryFile {
 public:
  TrajectoryFile(const fs::path& target, TrajectoryCompression compression) : file_(target) {
    if (compression == TrajectoryCompression::kZstd) {
      zstd_.emplace();
    }
  }

  void write(std::string_view text) {
    if (!zstd_) {
      put(text);
      return;
    }
    zstd_->write(text, frame_);
    put(frame_);
    frame_.clear();
  }

  /// Ends the file (and the frame) and publishes it; returns its bytes' SHA-256.
  std::string commit() {
    if (zstd_) {
      zstd_->finish(frame_);
      put(frame_);
      frame_.clear();
    }
    file_.commit();
    return hash_.hex();
  }

 private:
  void put(std::string_view bytes) {
    file_.write(bytes);
    hash_.update(bytes);
  }

  AtomicFile file_;
  Sha256 hash_;
  std::optional<vpf::sim::ZstdWriter> zstd_;
  std::string frame_;  // compressed bytes ready to go out
};

/// The body of a worker process. Never returns.
[[noreturn]] inline void worker_main(const RunPlan& plan, const SeedFn& fn, std::uint64_t seed,
                                     pid_t parent, std::atomic<double>* clock,
                                     std::atomic<double>* delivered) {
  // die with the parent, even if it already died between fork and prctl
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) {
    ::_exit(99);
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGHUP, SIG_DFL);
  // stdout belongs to the parent's table; anything a dependency prints goes to stderr
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  const RunPaths paths(plan);
  try {
    if (env_seed_listed("VPFSIM_TEST_CRASH_SEED", seed)) {
      std::signal(SIGSEGV, SIG_DFL);
      std::raise(SIGSEGV);
    }
    const auto t0 = std::chrono::steady_clock::now();
    // the trajectory streams to its file as the seed runs (memory stays flat however long the
    // seed), compressed and hashed on the way for the record
    std::optional<TrajectoryFile> trajectory;
    const auto put = [&](std::string_view text) {
      trajectory->write(text);
    };
    // only for the progress line on a terminal: the samples carry the simulated time and
    // each robot's first "delivered"
    std::vector<char> seen_delivered(clock != nullptr ? plan.robots.size() : 0, 0);
    double delivered_count = 0;
    const auto note_progress = [&](const vpf::sim::TrajectorySample& sample) {
      clock->store(sample.time_s, std::memory_order_relaxed);
      const auto r = static_cast<std::size_t>(sample.robot);
      if (delivered != nullptr && r < seen_delivered.size() && seen_delivered[r] == 0 &&
          sample.status == "delivered") {
        seen_delivered[r] = 1;
        delivered->store(++delivered_count, std::memory_order_relaxed);
      }
    };
    if (delivered != nullptr) {
      delivered->store(0, std::memory_order_relaxed);
    }
    vpf::sim::SampleSink sink;
    if (plan.trajectories) {
      trajectory.emplace(paths.trajectory(seed), plan.compression);
      put(std::string(kTrajectoryHeader) + "\n");
      sink = [&put, &plan, clock, &note_progress,
              line = std::string()](const vpf::sim::TrajectorySample& sample) mutable {
        line = trajectory_row(sample, plan.control_period);
        line += '\n';
        put(line);
        if (clock != nullptr) {
          note_progress(sample);
        }
      };
    } else if (clock != nullptr) {
      sink = note_progress;
    }
    vpf::sim::SeedResult r = fn(seed, sink);
    r.seed = seed;
    std::string trajectory_sha256;
    if (trajectory) {
      for (const auto& sample : r.trajectory) {
        sink(sample);
      }
      trajectory_sha256 = trajectory->commit();
    }
    if (const char* d = std::getenv("VPFSIM_TEST_SEED_DELAY_MS"); d != nullptr) {
      if (const auto ms = parse_u64(d)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(*ms));
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Json meta = Json::object();
    meta["seed"] = Json(seed);
    meta["outcome"] = Json(r.outcome);
    meta["wall_s"] = json_number(wall);
    meta["host"] = Json(host_name());
    meta["pid"] = Json(static_cast<long>(::getpid()));
    meta["finished_utc"] = Json(utc_now());
    atomic_write(paths.meta(seed), json_pretty(meta));
    // the record last: its presence means the seed is done
    atomic_write(paths.record(seed),
                 make_record(record_keys(plan, trajectory_sha256), r, plan.control_period));
  } catch (const IoError& e) {
    // not the seed's fault (disk full, permissions): the parent stops the whole run
    std::fprintf(stderr, "vpfsim: seed %llu: error: %s\n", static_cast<unsigned long long>(seed),
                 e.what());
    std::fflush(stderr);
    ::_exit(kWorkerIoExit);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpfsim: seed %llu: error: %s\n", static_cast<unsigned long long>(seed),
                 e.what());
    std::fflush(stderr);
    ::_exit(kWorkerExceptionExit);
  } catch (...) {
    std::fprintf(stderr, "vpfsim: seed %llu: error: unknown exception\n",
                 static_cast<unsigned long long>(seed));
    ::_exit(kWorkerExceptionExit);
  }
  std::fflush(stderr);
  ::_exit(0);
}

}  // namespace detail

namespace detail {

/// Installs the stop handlers (SIGINT, SIGTERM, SIGHUP) for its lifetime. No SA_RESTART, so a
/// blocking waitpid returns EINTR and the pool notices at once.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};

    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    g_stop_signal = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
    sigaction(SIGHUP, &sa, &old_hup_);
  }

  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGHUP, &old_hup_, nullptr);
  }

 private:
  struct sigaction old_int_ {};

  struct sigaction old_term_ {};

  struct sigaction old_hup_ {};
};

/// A running worker.
struct Running {
  std::uint64_t seed = 0;
  std::chrono::steady_clock::time_point start;
  std::size_t slot = 0;  ///< its SimClocks slot
};

/// The live workers. The destructor kills and reaps whatever is left, also when an exception
/// leaves execute(), and removes their temporary files.
class Workers {
 public:
  explicit Workers(const RunPaths& paths) : paths_(paths) {}

  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  ~Workers() { kill_all(); }

  /// The first SimClocks slot no running worker has.
  [[nodiscard]] std::size_t free_slot() const {
    std::size_t slot = 0;
    while (std::any_of(running_.begin(), running_.end(), [slot](const auto& r) {
      return r.second.slot == slot;
    })) {
      ++slot;
    }
    return slot;
  }

  void add(pid_t pid, std::uint64_t seed, std::size_t slot) {
    running_.emplace(pid, Running{seed, std::chrono::steady_clock::now(), slot});
  }

  /// The simulated time of every running worker's seed (-1 where it has none yet).
  [[nodiscard]] std::vector<double> sim_times(const SimClocks& clocks) const {
    return read(clocks, &SimClocks::slot);
  }

  /// The robots delivered so far by every running worker's seed, in sim_times()'s order.
  [[nodiscard]] std::vector<double> deliveries(const SimClocks& clocks) const {
    return read(clocks, &SimClocks::delivered);
  }

  [[nodiscard]] std::size_t size() const { return running_.size(); }

  [[nodiscard]] bool empty() const { return running_.empty(); }

  /// Removes and returns the worker `pid` (nullopt if it is not one of ours).
  std::optional<Running> take(pid_t pid) {
    const auto it = running_.find(pid);
    if (it == running_.end()) {
      return std::nullopt;
    }
    const Running r = it->second;
    running_.erase(it);
    return r;
  }

  void forget_tmp_files(pid_t pid) const {
    remove_tmp_files(paths_.seeds, pid);
    remove_tmp_files(paths_.trajectories, pid);
  }

  void kill_all() {
    for (const auto& [pid, r] : running_) {
      ::kill(pid, SIGKILL);
    }
    for (const auto& [pid, r] : running_) {
      int st = 0;
      ::waitpid(pid, &st, 0);
      forget_tmp_files(pid);
    }
    running_.clear();
  }

 private:
  /// One of the shared values (`which` of SimClocks) of every running worker; -1 without one.
  [[nodiscard]] std::vector<double> read(const SimClocks& clocks,
                                         std::atomic<double>* (SimClocks::*which)(std::size_t)
                                             const) const {
    std::vector<double> out;
    for (const auto& [pid, r] : running_) {
      const std::atomic<double>* c = (clocks.*which)(r.slot);
      out.push_back(c != nullptr ? c->load(std::memory_order_relaxed) : -1.0);
    }
    return out;
  }

  const RunPaths& paths_;
  std::map<pid_t, Running> running_;
};

/// The seeds of the plan still to run. A seed is done when it has a complete record of this
/// scenario and binary that is not `crashed`, and, when trajectories are on, a trajectory file
/// whose SHA-256 is the one its record names (a truncated or edited file is not trusted);
/// anything else of it is removed so that it is redone from scratch.
inline std::vector<std::uint64_t> pending_seeds(const RunPlan& plan, const RunPaths& paths,
                                                RunReport& report) {
  std::vector<std::uint64_t> pending;
  for (const std::uint64_t s : plan.seeds) {
    const auto rec = load_record(paths, s);
    std::error_code ec;
    const bool done =
        rec && rec->hash == plan.hash && !rec->crashed() &&
        rec->executable_sha256 == plan.binary.sha256 &&
        (!plan.trajectories || (!rec->trajectory_sha256.empty() &&
                                sha256_file(paths.trajectory(s)) == rec->trajectory_sha256));
    if (done) {
      ++report.resumed;
      continue;
    }
    fs::remove(paths.record(s), ec);
    fs::remove(paths.meta(s), ec);
    fs::remove(paths.trajectory(s), ec);
    pending.push_back(s);
  }
  return pending;
}

/// Writes the `crashed` record (and metadata) of a worker that died.
inline void record_crash(const RunPlan& plan, const RunPaths& paths, pid_t pid, const Running& r,
                         const std::string& reason) {
  std::error_code ec;
  fs::remove(paths.trajectory(r.seed), ec);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
  Json meta = Json::object();
  meta["seed"] = Json(r.seed);
  meta["outcome"] = Json("crashed");
  meta["crash_reason"] = Json(reason);
  meta["wall_s"] = json_number(wall);
  meta["host"] = Json(host_name());
  meta["pid"] = Json(static_cast<long>(pid));
  meta["finished_utc"] = Json(utc_now());
  atomic_write(paths.meta(r.seed), json_pretty(meta));
  atomic_write(paths.record(r.seed),
               make_crash_record(record_keys(plan), r.seed, plan.robots, reason));
  if (plan.progress) {
    std::fputs("\r\033[K", stderr);
  }
  std::fprintf(stderr, "vpfsim: seed %llu crashed (%s); the other seeds are unaffected\n",
               static_cast<unsigned long long>(r.seed), reason.c_str());
}

/// Why a finished worker did not leave a complete record: "" when it did, else the crash
/// reason (SIGSEGV, exception, exit_N, no_record).
inline std::string crash_reason(const RunPaths& paths, std::uint64_t seed, int status) {
  if (WIFSIGNALED(status)) {
    return signal_name(WTERMSIG(status));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    return WEXITSTATUS(status) == kWorkerExceptionExit
               ? "exception"
               : "exit_" + std::to_string(WEXITSTATUS(status));
  }
  return load_record(paths, seed) ? std::string() : std::string("no_record");
}

/// Runs `pending` with at most plan.jobs workers until done, a stop signal, or a worker that
/// could not write (then returns its message).
inline std::string run_pool(const RunPlan& plan, const SeedFn& fn, const RunPaths& paths,
                            const std::vector<std::uint64_t>& pending, Workers& workers,
                            Progress& progress, RunReport& report) {
  const pid_t self = ::getpid();
  const std::size_t jobs = static_cast<std::size_t>(std::max(1, plan.jobs));
  const SimClocks clocks(progress.redraws() ? jobs : 0);
  std::size_t next = 0;
  while ((next < pending.size() || !workers.empty()) && g_stop_signal == 0) {
    // keep J workers busy
    while (next < pending.size() && workers.size() < jobs && g_stop_signal == 0) {
      std::fflush(stdout);
      std::fflush(stderr);
      const std::size_t slot = workers.free_slot();
      const pid_t pid = ::fork();
      if (pid < 0) {
        if (workers.empty()) {
          throw IoError(std::string("fork failed: ") + std::strerror(errno));
        }
        break;  // retry after a worker has finished
      }
      if (pid == 0) {
        if (g_lock_fd >= 0) {
          ::close(g_lock_fd);  // only the parent holds the directory lock
        }
        std::atomic<double>* clock = clocks.slot(slot);
        if (clock != nullptr) {
          clock->store(-1.0, std::memory_order_relaxed);
        }
        worker_main(plan, fn, pending[next], self, clock, clocks.delivered(slot));
      }
      workers.add(pid, pending[next++], slot);
    }
    int st = 0;
    // on a terminal poll, so that the line is redrawn while long seeds run
    const pid_t pid = ::waitpid(-1, &st, progress.redraws() ? WNOHANG : 0);
    if (pid == 0) {
      progress.tick(workers.sim_times(clocks), workers.deliveries(clocks));
      ::usleep(50000);  // a stop signal cuts it short
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) {
        continue;
      }
      break;  // ECHILD: nothing left
    }
    const auto r = workers.take(pid);
    if (!r) {
      continue;  // not one of ours
    }
    workers.forget_tmp_files(pid);
    if (g_stop_signal != 0) {
      continue;  // its death may be the interrupt itself: not a crash
    }
    ++report.ran;
    if (WIFEXITED(st) && WEXITSTATUS(st) == kWorkerIoExit) {
      return "seed " + std::to_string(r->seed) + " could not write its outputs in " +
             plan.out.string() + " (see above); the run stopped, continue it with --resume";
    }
    const std::string why = crash_reason(paths, r->seed, st);
    if (!why.empty()) {
      record_crash(plan, paths, pid, *r, why);
      ++report.crashed;
    }
    const auto rec = why.empty() ? load_record(paths, r->seed) : std::nullopt;
    progress.advance(report.crashed, r->seed, rec ? rec->outcome : std::string("crashed"),
                     workers.sim_times(clocks));
  }
  return "";
}

}  // namespace detail

/// Runs the plan's seeds that are not done yet and writes the final files. `fn` runs in forked
/// children only. Throws IoError when outputs cannot be written (the directory stays resumable).
inline RunReport execute(const RunPlan& plan, const SeedFn& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = utc_now();
  const RunPaths paths(plan);
  DirLock lock;
  prepare_dir(plan, lock, started);

  RunReport report;
  const std::vector<std::uint64_t> pending = detail::pending_seeds(plan, paths, report);
  {
    // stop cleanly on ^C / TERM / HUP: kill the workers, keep what is done
    const detail::StopSignals stop_signals;
    const Progress::Mode mode = plan.progress     ? Progress::Mode::kBar
                                : plan.seed_lines ? Progress::Mode::kLines
                                                  : Progress::Mode::kOff;
    Progress progress(mode, plan.seeds.size(), static_cast<std::size_t>(report.resumed),
                      plan.t_max_s, plan.progress_label);
    progress.count_deliveries(plan.robots.size());
    detail::Workers workers(paths);
    const std::string io_failure =
        detail::run_pool(plan, fn, paths, pending, workers, progress, report);
    workers.kill_all();
    progress.finish();
    report.signal = detail::g_stop_signal;
    report.interrupted = report.signal != 0 || !io_failure.empty();
    if (!io_failure.empty()) {
      try {
        write_manifest(plan, "failed", started, utc_now(), 0, Json::object(), {});
      } catch (const IoError&) {
        // the disk that failed the worker may fail this too; the old manifest stays
      }
      throw IoError(io_failure);
    }
  }

  // stream the records in seed order into the assembled files (written only when the run
  // is complete); the report keeps just the fields the table needs
  std::optional<Tables> tables;
  if (!report.interrupted) {
    tables.emplace(plan.out);
  }
  report.records.reserve(plan.seeds.size());
  for (const std::uint64_t s : plan.seeds) {
    auto rec = load_record(paths, s);
    if (rec) {
      if (tables) {
        tables->append(*rec);
      }
      report.records.push_back(table_fields(std::move(*rec)));
    } else if (!report.interrupted) {
      throw IoError("seed " + std::to_string(s) + " has no complete record in " +
                    paths.seeds.string());
    }
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json extra = Json::object();
  Json counts = Json::object();
  counts["seeds"] = Json(plan.seeds.size());
  counts["done"] = Json(report.records.size());
  counts["resumed"] = Json(report.resumed);
  counts["crashed"] = Json(report.crashed);
  extra["counts"] = counts;
  if (report.interrupted) {
    write_manifest(plan, "interrupted", started, utc_now(), report.wall_s, extra, report.records);
    return report;
  }
  // all three or none: a full disk must not leave a new summary.csv beside an old robots.csv
  // (scripts take a summary.csv for a finished run)
  std::string failure;
  try {
    Json done = extra;
    done["outputs"] = tables->hashes();
    const auto manifest = manifest_file(plan, report.crashed > 0 ? "crashed" : "complete", started,
                                        utc_now(), report.wall_s, done, report.records);
    commit_together({&tables->summary, &tables->robots, manifest.get()});
  } catch (const IoError& e) {
    failure = e.what();
  }
  if (!failure.empty()) {
    // the tables' temporaries are gone now, which frees the space a full disk needs for a
    // manifest that says so rather than one still saying "running"
    tables.reset();
    extra["error"] = Json(failure);
    try {
      write_manifest(plan, "failed", started, utc_now(), report.wall_s, extra, report.records);
    } catch (const IoError&) {
      // the disk is still full: the old "running" manifest stays, resumable all the same
    }
    throw IoError(failure + "; every seed is kept in " + paths.seeds.string() +
                  ": free some space and continue with --resume");
  }
  lock.remove_on_release(true);
  return report;
}

}  // namespace vpfsim
