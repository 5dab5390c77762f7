// How the hand-partitioned parallel loops of the DEM core split their items among threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace silo::dem {

/// Splits [0, n) into `parts` contiguous ranges, the same way for any caller, in part order: what
/// each block writes into its own buffer then lands in item order when the buffers are joined.
inline std::pair<std::size_t, std::size_t> block_range(std::size_t n, int parts, int part) {
  const std::size_t base = n / parts, extra = n % parts;
  const std::size_t p = static_cast<std::size_t>(part);
  const std::size_t begin = p * base + std::min(p, extra);
  return {begin, begin + base + (p < extra ? 1 : 0)};
}

/// How many blocks a loop over n items is cut into when the blocks are handed out to the threads
/// as they come free (the cost per item varies a lot: a bed below, falling beans above), and each
/// block writes a buffer of its own that is joined in block order. One block on one thread.
inline int work_blocks(std::size_t n, int threads) {
  if (threads <= 1) return 1;
  return static_cast<int>(
      std::max<std::size_t>(1, std::min<std::size_t>(n / 256, 16 * static_cast<std::size_t>(threads))));
}

/// The blocks' buffers joined in block order into `out`, replacing what it held: their items in
/// item order, whichever thread filled which block.
template <typename T>
void join_blocks(const std::vector<std::vector<T>>& buffers, std::vector<T>& out) {
  std::size_t total = 0;
  for (const auto& buffer : buffers) total += buffer.size();
  out.resize(total);
  auto next = out.begin();
  for (const auto& buffer : buffers) next = std::copy(buffer.begin(), buffer.end(), next);
}

}  // namespace silo::dem
