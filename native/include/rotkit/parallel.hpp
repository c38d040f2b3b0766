// Work split between two threads, for the core's and the bindings' long loops.
// Always two, whatever the core count: a sum taken in parts is rounded per
// part, so a fixed split keeps results the same on every machine. f must be
// safe to run twice at once on different parts; an exception from either part
// (std::bad_alloc: the core returns a Status for bad input) is rethrown once
// both end.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <thread>
#include <utility>

namespace rotkit {

// Work items from which an elementwise loop is worth a second thread (the
// bindings' batches, the Euler solutions of a sequence).
inline constexpr std::size_t kParallelItems = 1 << 12;

// f(0) here and f(1) on a second thread when threaded, else f(0) alone.
template <class F>
void run_two(bool threaded, F&& f) {
  if (!threaded) {
    f(0);
    return;
  }
  std::exception_ptr err;
  std::thread other([&] {
    try {
      f(1);
    } catch (...) {
      err = std::current_exception();
    }
  });
  try {
    f(0);
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (err) std::rethrow_exception(err);
}

// Items [0, n) taken from both ends: f(0, i) here for i = 0, 1, 2, ... and, when threaded, f(1, i) on a
// second thread for i = n - 1, n - 2, ..., each until the two meet, so each item is taken exactly once and a
// thread that runs slower or starts late (a busy machine) takes fewer; each thread's items are a run of
// neighbours. Which thread takes which item varies from call to call: what f computes must not depend on it
// (results kept per item and combined in item order after). n < 2^32.
template <class F>
void run_from_both_ends(bool threaded, std::size_t n, F&& f) {
  if (!threaded) {
    for (std::size_t i = 0; i < n; ++i) f(0, i);
    return;
  }
  std::atomic<std::uint64_t> ends{static_cast<std::uint64_t>(n) << 32};  // low word: the front's next, high: the back's end
  run_two(true, [&](int side) {
    std::uint64_t e = ends.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = e & 0xFFFFFFFFu, back = e >> 32;
      if (front >= back) return;
      const std::uint64_t next = side == 0 ? e + 1 : e - (std::uint64_t(1) << 32);
      if (!ends.compare_exchange_weak(e, next, std::memory_order_relaxed)) continue;  // e reloaded
      f(side, static_cast<std::size_t>(side == 0 ? front : back - 1));
      e = ends.load(std::memory_order_relaxed);
    }
  });
}

// f(0, n) here, or when n >= min_items f(0, n / 2) here and f(n / 2, n) on a
// second thread.
template <class F>
void split_in_two(std::size_t n, std::size_t min_items, F&& f) {
  const bool threaded = n >= min_items && n >= 2;
  const std::size_t mid = threaded ? n / 2 : n;
  run_two(threaded, [&](int part) {
    if (part)
      f(mid, n);
    else
      f(std::size_t(0), mid);
  });
}

// split_in_two for elementwise loops (each item's result its own, so the split cannot change it): on
// two threads only while no other such split runs in the process. Two callers at once (the fitted
// conversion's passes on a pool's two threads) then each keep to their own thread instead of four threads
// sharing two cores.
// The shared splits running on two threads now (one count for the process: an inline variable, not a
// static of each instantiation).
inline std::atomic<int> shared_splits_running{0};

template <class F>
void split_in_two_shared(std::size_t n, std::size_t min_items, F&& f) {
  std::atomic<int>& running = shared_splits_running;
  if (n < min_items || n < 2 || running.fetch_add(1) > 0) {
    if (n >= min_items && n >= 2) {
      running.fetch_sub(1);
    }
    f(std::size_t(0), n);
    return;
  }
  struct Leave {
    ~Leave() { shared_splits_running.fetch_sub(1); }
  } leave;
  split_in_two(n, min_items, std::forward<F>(f));
}

}  // namespace rotkit
