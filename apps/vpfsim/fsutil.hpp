// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Durable file operations of vpfsim: atomic replace (temp in the same directory, fsync, rename,
/// fsync of the directory), stale-temp clean-up, an advisory run lock, and small helpers.
/// Header-only so that the unit tests (tests/app) can use it without the vpfsim executable.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vpfsim {

namespace fs = std::filesystem;

/// An I/O failure (disk full, permission, ...). main() maps it to exit status 1.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The marker every temporary file name contains: `<final name>.tmp.<pid>.<n>`.
inline constexpr std::string_view kTmpMarker = ".tmp.";

inline std::string errno_text(int err) {
  return std::strerror(err);
}

/// Writes all of `data` to `fd`; throws IoError naming `what` on failure.
inline void write_all(int fd, std::string_view data, const std::string& what) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      throw IoError("cannot write " + what + ": " + errno_text(errno));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

/// fsync of a directory, so that a rename inside it is durable.
inline void fsync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    throw IoError("cannot open directory " + dir.string() + ": " + errno_text(errno));
  }
  // some file systems refuse fsync on directories (EINVAL); that is not a data loss
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    ::close(fd);
    throw IoError("cannot fsync directory " + dir.string() + ": " + errno_text(err));
  }
  ::close(fd);
}

/// Name of a fresh temporary file beside `target` (same directory, so rename is atomic).
inline fs::path tmp_path_for(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return fs::path(target.string() + std::string(kTmpMarker) + std::to_string(::getpid()) + "." +
                  std::to_string(counter++));
}

/// A file written in pieces that replaces `target` atomically and durably on commit(): a
/// reader sees the old file or the complete new one, never a prefix. Without commit() (an
/// exception on the way) the temp file is removed. Throws IoError. Pieces are buffered (up to
/// kBuffer bytes): the assembled files are written a line at a time, and a syscall per line
/// would cost more than the lines.
class AtomicFile {
 public:
  static constexpr std::size_t kBuffer = 64 * 1024;

  explicit AtomicFile(const fs::path& target) : target_(target), tmp_(tmp_path_for(target)) {
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw IoError("cannot create " + tmp_.string() + ": " + errno_text(errno));
    }
  }

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  ~AtomicFile() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    if (fd_ >= 0 || prepared_) {
      ::unlink(tmp_.c_str());
    }
  }

  void write(std::string_view data) {
    if (buf_.size() + data.size() > kBuffer) {
      flush();
    }
    if (data.size() >= kBuffer) {
      write_all(fd_, data, tmp_.string());
    } else {
      buf_.append(data);
    }
  }

  void commit() {
    prepare();
    publish();
  }

  /// The first half of commit(): everything written, flushed and synced, where a full disk
  /// shows. Several files that belong together are all prepared, then all published, so a
  /// failure leaves none of them replaced rather than some.
  void prepare() {
    flush();
    if (::fsync(fd_) != 0) {
      throw IoError("cannot fsync " + tmp_.string() + ": " + errno_text(errno));
    }
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
      const int err = errno;
      ::unlink(tmp_.c_str());
      throw IoError("cannot close " + tmp_.string() + ": " + errno_text(err));
    }
    prepared_ = true;
  }

  /// The second half of commit(): the prepared file replaces the target.
  void publish() {
    prepared_ = false;
    if (::rename(tmp_.c_str(), target_.c_str()) != 0) {
      const int err = errno;
      ::unlink(tmp_.c_str());
      throw IoError("cannot rename " + tmp_.string() + " to " + target_.string() + ": " +
                    errno_text(err));
    }
    fsync_dir(target_.has_parent_path() ? target_.parent_path() : fs::path("."));
  }

 private:
  void flush() {
    write_all(fd_, buf_, tmp_.string());
    buf_.clear();
  }

  fs::path target_, tmp_;
  int fd_ = -1;
  bool prepared_ = false;  // closed, not yet renamed: the destructor removes it
  std::string buf_;
};

/// Commits files that belong together (a run's summary.csv, robots.csv and manifest.json):
/// all are prepared before any is published, in the order given, so a full disk replaces
/// none of them rather than some.
inline void commit_together(std::initializer_list<AtomicFile*> files) {
  for (AtomicFile* f : files) {
    f->prepare();
  }
  for (AtomicFile* f : files) {
    f->publish();
  }
}

/// Replaces `target` with `data` atomically and durably (see AtomicFile).
inline void atomic_write(const fs::path& target, std::string_view data) {
  AtomicFile f(target);
  f.write(data);
  f.commit();
}

/// The whole file, or nullopt when it cannot be opened or read. Read straight into a string of
/// the file's size: a stream and its str() copy held three times a large manifest's size.
inline std::optional<std::string> read_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return std::nullopt;
  }
  std::string out;

  struct stat st {};

  if (::fstat(fd, &st) == 0 && st.st_size > 0) {
    out.reserve(static_cast<std::size_t>(st.st_size));
  }
  char buf[16384];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) {
      break;
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

/// True when `name` is one of our temporary files.
inline bool is_tmp_name(const std::string& name) {
  return name.find(kTmpMarker) != std::string::npos;
}

/// Removes temporary files left in `dir` (not recursive). Returns how many were removed.
/// With `pid` > 0 only the temporaries created by that process are removed.
inline int remove_tmp_files(const fs::path& dir, long pid = 0) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return 0;
  }
  const std::string mine = std::string(kTmpMarker) + std::to_string(pid) + ".";
  int removed = 0;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!is_tmp_name(name)) {
      continue;
    }
    if (pid > 0 && name.find(mine) == std::string::npos) {
      continue;
    }
    std::error_code rm_ec;
    if (fs::remove(entry.path(), rm_ec)) {
      ++removed;
    }
  }
  return removed;
}

/// True when `dir` does not exist or has no entries.
inline bool is_missing_or_empty(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    return true;
  }
  return fs::is_directory(dir, ec) && fs::is_empty(dir, ec);
}

/// The lock file of a run directory.
inline constexpr const char* kLockName = ".lock";

/// The lock's descriptor, for forked workers to close at once: a worker holding it would keep
/// the directory locked after its parent was killed, until the kernel reaps the worker.
inline int g_lock_fd = -1;

/// An exclusive advisory lock on `<dir>/.lock` (flock; a file rather than the directory itself,
/// since NFS emulates flock with POSIX locks, which need a file open for writing), held for the
/// life of the object: two vpfsim processes never write one directory. The file is removed on
/// release, so a finished run leaves none behind; a waiter that locked the removed file notices
/// (its inode is no longer the path's) and tries again on the new one.
class DirLock {
 public:
  DirLock() = default;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

  ~DirLock() { release(remove_on_release_); }

  /// Takes the lock, waiting up to 3 s; false (with `holder` set to the recorded pid, if any)
  /// when another process still has it. Throws IoError when the lock file cannot be created.
  bool acquire(const fs::path& dir, std::string& holder) {
    path_ = dir / kLockName;
    // workers of a run killed a moment ago still hold the lock until the kernel has reaped
    // them (PR_SET_PDEATHSIG is asynchronous): give them a few seconds before refusing
    for (int attempt = 0; attempt < 60; ++attempt) {
      created_ = false;
      fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
      if (fd_ >= 0) {
        created_ = true;
      } else if (errno == EEXIST) {
        fd_ = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
      }
      if (fd_ < 0) {
        if (errno == ENOENT) {
          continue;  // removed by its holder between our two opens
        }
        throw IoError("cannot create " + path_.string() + ": " + errno_text(errno));
      }
      if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) {
        struct stat mine {};

        struct stat now {};

        if (::fstat(fd_, &mine) == 0 && ::stat(path_.c_str(), &now) == 0 &&
            mine.st_ino == now.st_ino && mine.st_dev == now.st_dev) {
          g_lock_fd = fd_;
          remove_on_release_ = created_;
          // record who holds it (informational only)
          if (::ftruncate(fd_, 0) == 0) {
            const std::string pid = std::to_string(::getpid()) + "\n";
            const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
            (void)written;
          }
          return true;
        }
        // we locked a file its holder had just removed: not the lock any more
      }
      ::close(fd_);
      fd_ = -1;
      ::usleep(50000);
    }
    holder = read_file(path_).value_or("");
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) {
      holder.pop_back();
    }
    return false;
  }

  /// Whether the destructor removes the lock file: by default only when acquire() made it (a
  /// directory of someone else's keeps no trace of a refused run); a run sets it once the
  /// directory is known to be a vpfsim run directory.
  void remove_on_release(bool remove) { remove_on_release_ = remove; }

  /// Unlocks; with `remove_file` the lock file goes first (while still locked, so no other
  /// process can hold it at that moment).
  void release(bool remove_file) {
    if (fd_ < 0) {
      return;
    }
    if (remove_file) {
      ::unlink(path_.c_str());
    }
    ::close(fd_);
    fd_ = -1;
    g_lock_fd = -1;
  }

 private:
  fs::path path_;
  int fd_ = -1;
  bool created_ = false;
  bool remove_on_release_ = false;
};

/// Files in `dir` whose names start with `prefix` and end with `suffix`, sorted.
inline std::vector<std::string> list_names(const fs::path& dir, const std::string& prefix,
                                           const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return out;
  }
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() >= prefix.size() + suffix.size() &&
        name.compare(0, prefix.size(), prefix) == 0 &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        !is_tmp_name(name)) {
      out.push_back(name);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Atomically points the symlink `link` at `target` (a relative path): a new link beside it,
/// then rename over the old one. Returns false (leaving things alone) if `link` is not a symlink.
inline bool update_symlink(const fs::path& link, const fs::path& target) {
  std::error_code ec;
  const auto st = fs::symlink_status(link, ec);
  if (fs::exists(st) && !fs::is_symlink(st)) {
    return false;
  }
  const fs::path tmp = tmp_path_for(link);
  fs::create_symlink(target, tmp, ec);
  if (ec) {
    return false;
  }
  if (::rename(tmp.c_str(), link.c_str()) != 0) {
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

/// Starts `args` (args[0] the program: a path, or looked up in PATH when it has no '/'; no
/// shell) with stdin from /dev/null and stdout and stderr into `log`, truncated or appended
/// to. Returns 0 with the child's `pid`, or posix_spawn's error number. One place for the
/// tools vpfsim runs (rsvg-convert, ffmpeg, qemu-system-arm).
inline int spawn_logged(std::vector<std::string> args, const fs::path& log, bool append,
                        pid_t& pid) {
  std::vector<char*> argv;
  for (auto& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  const int rc = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc;
}

}  // namespace vpfsim
