// Two-thread splitting for the bindings' long loops (the machine kind has two
// cores). Call without the GIL; f must be safe to run on two ranges at once.
#pragma once

#include <cstddef>
#include <exception>
#include <thread>

namespace rotkit::bind {

// Work items from which a loop is split in two.
inline constexpr std::size_t kParallelItems = 1 << 12;

// Runs f(0, n) here, or when n >= min_items f(0, n / 2) here and f(n / 2, n)
// on a second thread; an exception from either is rethrown after both finish
// (the first half's first). split_in_two(2, 2, f) runs f(0, 1) and f(1, 2).
template <class F>
void split_in_two(std::size_t n, std::size_t min_items, F&& f) {
  if (n < min_items || n < 2) {
    f(std::size_t(0), n);
    return;
  }
  const std::size_t mid = n / 2;
  std::exception_ptr err;
  std::thread other([&] {
    try {
      f(mid, n);
    } catch (...) {
      err = std::current_exception();
    }
  });
  try {
    f(std::size_t(0), mid);
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (err) std::rethrow_exception(err);
}

}  // namespace rotkit::bind
