// Counter-based random streams: a stream is a pure function of (seed, stream id), so the numbers a
// particle or an insertion attempt draws do not depend on the thread that draws them nor on the
// order of the threads. SplitMix64 (Steele, Lea and Flood 2014) as the mixing function.
#pragma once

#include <cstdint>

namespace silo::dem {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// An independent stream of uniform numbers for one (seed, stream id) pair.
class RandomStream {
public:
  RandomStream(std::uint64_t seed, std::uint64_t stream)
      : state_(splitmix64(seed ^ splitmix64(stream + 0x632BE59BD9B4E019ull))) {}

  std::uint64_t next_u64() {
    state_ += 0x9E3779B97F4A7C15ull;
    return splitmix64(state_);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
  std::uint64_t state_;
};

}  // namespace silo::dem
