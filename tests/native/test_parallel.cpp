#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "rotkit/parallel.hpp"

namespace rotkit {
namespace {

// split_in_two_shared covers every item exactly once, on two threads when it runs alone, and on the calling
// thread alone while another shared split is running (two callers at once: no four threads).
TEST(Parallel, SharedSplitCoversEveryItemOnceAndKeepsToOneThreadWhenAnotherRuns) {
  const std::size_t n = 1 << 14;
  std::vector<int> hits(n, 0);
  std::atomic<int> parts{0};
  split_in_two_shared(n, 16, [&](std::size_t a, std::size_t b) {
    ++parts;
    for (std::size_t i = a; i < b; ++i) ++hits[i];
  });
  EXPECT_EQ(parts.load(), 2);  // alone: split
  for (int h : hits) ASSERT_EQ(h, 1);

  // Inside a running shared split, a second one (from the other part's thread) does not split.
  std::atomic<int> inner_parts{0};
  std::vector<int> inner(n, 0);
  split_in_two_shared(n, 16, [&](std::size_t a, std::size_t b) {
    if (a == 0) {
      split_in_two_shared(n, 16, [&](std::size_t c, std::size_t d) {
        ++inner_parts;
        for (std::size_t i = c; i < d; ++i) ++inner[i];
      });
    }
    (void)b;
  });
  EXPECT_EQ(inner_parts.load(), 1);
  for (int h : inner) ASSERT_EQ(h, 1);

  // Under the item count: one part, and the next call splits again (nothing left counted as running).
  parts = 0;
  split_in_two_shared(8, 16, [&](std::size_t, std::size_t) { ++parts; });
  EXPECT_EQ(parts.load(), 1);
  parts = 0;
  split_in_two_shared(n, 16, [&](std::size_t, std::size_t) { ++parts; });
  EXPECT_EQ(parts.load(), 2);
}

}  // namespace
}  // namespace rotkit
