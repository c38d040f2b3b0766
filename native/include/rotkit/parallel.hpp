// Work split between two threads, for the core's and the bindings' long loops.
// Always two, whatever the core count: a sum taken in parts is rounded per
// part, so a fixed split keeps results the same on every machine. f must be
// safe to run twice at once on different parts; an exception from either part
// (std::bad_alloc: the core returns a Status for bad input) is rethrown once
// both end.
#pragma once

#include <cstddef>
#include <exception>
#include <thread>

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

}  // namespace rotkit
