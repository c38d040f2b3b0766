// Two-thread splitting for the bindings' long loops (rotkit/parallel.hpp). Call
// without the GIL.
#pragma once

#include <cstddef>

#include "rotkit/parallel.hpp"

namespace rotkit::bind {

// Work items from which a binding's loop is split in two.
inline constexpr std::size_t kParallelItems = 1 << 12;

}  // namespace rotkit::bind
