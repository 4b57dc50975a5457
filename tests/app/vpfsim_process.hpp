// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Running the vpfsim executable from a test (spawn, wait, run with its output captured) and
/// reading what it wrote: shared by the end-to-end tests of tests/app.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef VPFSIM_EXE
#error "VPFSIM_EXE must be defined by the build"
#endif

namespace vpf::e2e {

namespace fs = std::filesystem;

using Env = std::vector<std::pair<std::string, std::string>>;

// a short narrow_passage: a few seconds of simulated time per seed
inline const std::vector<std::string> kShort = {"--scenario", "narrow_passage", "--set",
                                                "termination.t_max=25"};

inline std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return in ? ss.str() : std::string("<missing ") + p.string() + ">";
}

inline fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("vpfsim_e2e_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline fs::path logs_dir() {
  return fs::temp_directory_path() / ("vpfsim_e2e_logs_" + std::to_string(::getpid()));
}

/// Removes the captured stdout/stderr files at the end of the test program.
class LogsCleanup : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(logs_dir()); }
};

// gtest owns the environment object; one for the whole test program (inline)
inline const ::testing::Environment* const kLogsCleanup = ::testing::AddGlobalTestEnvironment(
    new LogsCleanup);  // NOLINT(cppcoreguidelines-owning-memory)

struct Proc {
  pid_t pid = -1;
  fs::path out, err;
};

/// Starts vpfsim with `args` in `cwd`, stdout/stderr to files in `cwd`'s parent scratch dir.
inline Proc spawn(const std::vector<std::string>& args, const fs::path& cwd, const Env& env = {},
                  rlim_t fsize_limit = RLIM_INFINITY, rlim_t address_space_limit = RLIM_INFINITY) {
  const std::string tag = "p";
  static int counter = 0;
  Proc p;
  const fs::path logs = logs_dir();
  fs::create_directories(logs);
  p.out = logs / (tag + std::to_string(counter) + ".out");
  p.err = logs / (tag + std::to_string(counter++) + ".err");
  p.pid = ::fork();
  if (p.pid == 0) {
    if (::chdir(cwd.c_str()) != 0) {
      ::_exit(126);
    }
    const int o = ::open(p.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(p.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    // a clean environment for the Slurm defaults, then the test's additions
    for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_MAX",
                          "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_STEP", "SLURM_CPUS_PER_TASK",
                          "VPFSIM_TEST_CRASH_SEED", "VPFSIM_TEST_SEED_DELAY_MS"}) {
      ::unsetenv(v);
    }
    for (const auto& [k, v] : env) {
      ::setenv(k.c_str(), v.c_str(), 1);
    }
    if (fsize_limit != RLIM_INFINITY) {
      struct rlimit rl {};

      rl.rlim_cur = rl.rlim_max = fsize_limit;
      ::setrlimit(RLIMIT_FSIZE, &rl);
    }
    if (address_space_limit != RLIM_INFINITY) {
      struct rlimit rl {};

      rl.rlim_cur = rl.rlim_max = address_space_limit;
      ::setrlimit(RLIMIT_AS, &rl);
    }
    std::vector<char*> argv;
    std::string exe = VPFSIM_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return p;
}

struct Result {
  int status = -1;  ///< exit status, or 128 + signal
  std::string out, err;
};

inline Result wait_for(const Proc& p) {
  int st = 0;
  ::waitpid(p.pid, &st, 0);
  Result r;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.out = slurp(p.out);
  r.err = slurp(p.err);
  return r;
}

inline Result run(const std::vector<std::string>& args, const fs::path& cwd, const Env& env = {}) {
  return wait_for(spawn(args, cwd, env));
}

/// Every deterministic output file of a run directory, by relative path.
inline std::map<std::string, std::string> outputs(const fs::path& d) {
  std::map<std::string, std::string> out;
  if (!fs::exists(d)) {
    return out;
  }
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    const std::string rel = fs::relative(e.path(), d).string();
    if (e.is_regular_file() && rel != "manifest.json" && rel != ".lock" &&
        e.path().extension() != ".json") {
      out[rel] = slurp(e.path());
    }
  }
  return out;
}

inline ::testing::AssertionResult same_outputs(const fs::path& a, const fs::path& b) {
  const auto x = outputs(a);
  const auto y = outputs(b);
  if (x.empty()) {
    return ::testing::AssertionFailure() << a << " has no outputs";
  }
  for (const auto& [k, v] : x) {
    const auto it = y.find(k);
    if (it == y.end()) {
      return ::testing::AssertionFailure() << k << " missing in " << b;
    }
    if (it->second != v) {
      return ::testing::AssertionFailure() << k << " differs between " << a << " and " << b;
    }
  }
  for (const auto& [k, v] : y) {
    if (x.count(k) == 0) {
      return ::testing::AssertionFailure() << k << " only in " << b;
    }
  }
  return ::testing::AssertionSuccess();
}

inline int count_files(const fs::path& d, const std::string& suffix) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string name = e.path().filename().string();
    n += name.size() >= suffix.size() &&
                 name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
                 name.find(".tmp.") == std::string::npos
             ? 1
             : 0;
  }
  return n;
}

inline int count_tmp(const fs::path& d) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    n += e.path().filename().string().find(".tmp.") != std::string::npos ? 1 : 0;
  }
  return n;
}

inline std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) {
    out.push_back(l);
  }
  return out;
}

class VpfsimE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }

  void TearDown() override {
    if (!HasFailure()) {
      fs::remove_all(dir_);
    }
  }

  fs::path dir_;
};

/// The fields of a CSV line (no quoted commas in the tables read here).
inline std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) {
    out.push_back(f);
  }
  return out;
}

}  // namespace vpf::e2e
