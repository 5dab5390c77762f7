// How the hand-partitioned parallel loops of the DEM core split their items among threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>

namespace silo::dem {

/// Splits [0, n) into `parts` contiguous ranges, the same way for any caller, in part order: what
/// a thread writes into its own buffer then lands in item order when the buffers are joined.
inline std::pair<std::size_t, std::size_t> thread_range(std::size_t n, int parts, int part) {
  const std::size_t base = n / parts, extra = n % parts;
  const std::size_t p = static_cast<std::size_t>(part);
  const std::size_t begin = p * base + std::min(p, extra);
  return {begin, begin + base + (p < extra ? 1 : 0)};
}

}  // namespace silo::dem
