// One block of memory kept from one call to the next, for the core's and the bindings' large scratch
// arrays: pages faulted in afresh cost more than the work done in them (about 5 us a 4 KB page on a VM whose
// host takes freed memory back). A call that finds the block taken (another thread) or too small gets a
// new one; a returned block is kept if it is larger than the one kept and at most `limit` bytes, else freed.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>

namespace rotkit {

class KeptMemory {
 public:
  struct Block {
    void* data = nullptr;
    std::size_t bytes = 0;
  };

  // align: a power of two, or 0 for malloc's own alignment; `after` runs on a newly allocated block only.
  KeptMemory(std::size_t limit, std::size_t align = 0) : limit_(limit), align_(align) {}
  KeptMemory(const KeptMemory&) = delete;
  KeptMemory& operator=(const KeptMemory&) = delete;

  // At least `bytes` bytes (rounded up to the alignment). Throws std::bad_alloc.
  template <class After>
  Block take(std::size_t bytes, After&& after) {
    if (align_) bytes = (bytes + align_ - 1) / align_ * align_;
    if (bytes == 0) bytes = align_ ? align_ : 1;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (kept_.data && kept_.bytes >= bytes) return std::exchange(kept_, Block{});
    }
    Block b{align_ ? std::aligned_alloc(align_, bytes) : std::malloc(bytes), bytes};
    if (!b.data) throw std::bad_alloc();
    after(b);
    return b;
  }
  Block take(std::size_t bytes) {
    return take(bytes, [](const Block&) {});
  }

  void give(Block b) {
    if (b.bytes <= limit_) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!kept_.data || kept_.bytes < b.bytes) std::swap(b, kept_);  // keep the larger
    }
    std::free(b.data);
  }

 private:
  std::mutex mutex_;
  Block kept_;
  std::size_t limit_, align_;
};

}  // namespace rotkit
