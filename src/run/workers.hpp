// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Workers: a fixed team of threads inside one seed (issue #21, `--threads`). The caller is
/// worker 0 and size() - 1 threads wait for work, so a team of one is the plain loop. Jobs are
/// index ranges claimed in chunks; which worker runs which index changes from run to run, so a
/// job must make index i's result depend on i alone (the worker number only picks scratch
/// buffers). That is what keeps a seed's output byte-identical for every thread count.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace vpf::sim {

class Workers {
 public:
  /// A team of `threads` (values below 1 count as 1).
  explicit Workers(int threads) {
    const int n = std::max(threads, 1);
    threads_.reserve(static_cast<std::size_t>(n - 1));
    for (int w = 1; w < n; ++w) {
      threads_.emplace_back([this, w] {
        serve(w);
      });
    }
  }

  ~Workers() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      ++generation_;
      published_.store(generation_);
    }
    wake_.notify_all();
    for (auto& t : threads_) {
      t.join();
    }
  }

  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  /// Number of workers, the caller included (>= 1).
  [[nodiscard]] int size() const noexcept { return static_cast<int>(threads_.size()) + 1; }

  /// Calls fn(worker, i) once for every i in [0, count) and returns when all calls are done;
  /// the first exception a call throws is rethrown here (the other calls still run).
  void for_each(std::size_t count, const std::function<void(int, std::size_t)>& fn) {
    if (threads_.empty() || count <= 1) {
      for (std::size_t i = 0; i < count; ++i) {
        fn(0, i);
      }
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &fn;
      count_ = count;
      // chunks small enough to balance robots that cost very different amounts (a parked one
      // costs nothing), large enough that claiming them is noise
      chunk_ = std::max<std::size_t>(1, count / (static_cast<std::size_t>(size()) * 16));
      next_.store(0);
      busy_.store(threads_.size());
      error_ = nullptr;
      ++generation_;
      published_.store(generation_);
    }
    wake_.notify_all();
    work(0);
    // the others finish within microseconds of this thread: a short spin before sleeping,
    // as a wake-up through the condition variable costs tens of them
    spin_while([this] {
      return busy_.load() != 0;
    });
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] {
      return busy_.load() == 0;
    });
    job_ = nullptr;
    if (error_) {
      std::rethrow_exception(error_);
    }
  }

 private:
  void serve(int worker) {
    std::uint64_t seen = 0;
    for (;;) {
      // a tick hands out several jobs in quick succession (sensing and control, the radio,
      // clearance per sub-step): one is caught by spinning, not by a wake-up tens of
      // microseconds late that leaves the caller doing most of a short job alone (issue #21)
      spin_while([this, seen] {
        return published_.load() == seen;
      });
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] {
          return generation_ != seen;
        });
        seen = generation_;
        if (stopping_) {
          return;
        }
      }
      work(worker);
      if (busy_.fetch_sub(1) == 1) {
        std::lock_guard<std::mutex> lock(mutex_);  // the caller checks busy_ under it
        done_.notify_one();
      }
    }
  }

  void work(int worker) {
    for (;;) {
      const std::size_t begin = next_.fetch_add(chunk_);
      if (begin >= count_) {
        return;
      }
      const std::size_t end = std::min(count_, begin + chunk_);
      for (std::size_t i = begin; i < end; ++i) {
        try {
          (*job_)(worker, i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!error_) {
            error_ = std::current_exception();
          }
        }
      }
    }
  }

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::uint64_t generation_ = 0;
  bool stopping_ = false;
  const std::function<void(int, std::size_t)>* job_ = nullptr;
  std::size_t count_ = 0, chunk_ = 1;
  std::atomic<std::size_t> next_{0};
  std::atomic<std::size_t> busy_{0};
  std::atomic<std::uint64_t> published_{0};  ///< generation_, readable without the mutex

  /// Spins (yielding the core to anything else runnable) while busy() holds, for at most
  /// kSpin: long enough to bridge the gaps inside a tick, short enough to cost nothing when
  /// the seed is between ticks or waiting on a slow robot.
  template <class Busy>
  static void spin_while(Busy busy) {
    constexpr auto kSpin = std::chrono::microseconds(200);
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (busy() && std::chrono::steady_clock::now() < until) {
      std::this_thread::yield();
    }
  }

  std::exception_ptr error_;
};

/// fn(worker, i) for every i in [0, count): on `workers` when there are some, else in turn on
/// this thread (worker 0). The one switch between a seed with and without threads.
inline void for_each_index(Workers* workers, std::size_t count,
                           const std::function<void(int, std::size_t)>& fn) {
  if (workers != nullptr) {
    workers->for_each(count, fn);
    return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    fn(0, i);
  }
}

}  // namespace vpf::sim
