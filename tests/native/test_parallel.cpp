#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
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

// run_from_both_ends: every item exactly once, side 0 a prefix taken in ascending order and side 1 the
// rest in descending order; a side that is slow (here: each of its items takes a while) takes fewer; not
// threaded, side 0 takes all in order.
TEST(Parallel, BothEndsTakeEveryItemOnceFromTheirOwnEndAndTheSlowerTakesFewer) {
  const std::size_t n = 400;
  for (int slow : {-1, 0, 1}) {
    std::vector<int> side_of(n, -1);
    std::vector<std::size_t> order[2];
    run_from_both_ends(true, n, [&](int side, std::size_t i) {
      if (side == slow) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ASSERT_EQ(side_of[i], -1) << "item " << i << " taken twice";
      side_of[i] = side;
      order[side].push_back(i);
    });
    for (std::size_t i = 0; i < n; ++i) ASSERT_NE(side_of[i], -1) << "item " << i << " not taken";
    for (std::size_t k = 0; k < order[0].size(); ++k) EXPECT_EQ(order[0][k], k);  // a prefix, ascending
    for (std::size_t k = 0; k < order[1].size(); ++k) EXPECT_EQ(order[1][k], n - 1 - k);  // the rest, descending
    if (slow >= 0) EXPECT_LT(order[slow].size(), n / 2) << "slow side " << slow;  // a fixed split: n / 2
  }
  std::vector<std::size_t> alone;
  run_from_both_ends(false, 5, [&](int side, std::size_t i) {
    EXPECT_EQ(side, 0);
    alone.push_back(i);
  });
  EXPECT_EQ(alone, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace rotkit
