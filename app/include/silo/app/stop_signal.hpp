// The rule both `silo dem` and `silo validate` apply to the stop signals (SIGINT, SIGTERM, SIGHUP).
#pragma once

#include <time.h>

#include <atomic>
#include <cstdint>

namespace silo::app {

/// A stop signal that comes within this time of the first is the same request delivered twice, not
/// a second one: a batch system's time limit or `timeout` may signal both the process and its
/// group, milliseconds apart, and the run must then still write its checkpoint. A person who means
/// "end at once" signals again after it.
inline constexpr std::int64_t stop_signal_repeat_window_ns = 1'000'000'000;

/// Monotonic time in ns, for use inside a signal handler (clock_gettime is async-signal-safe).
inline std::int64_t monotonic_time_ns() noexcept {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

/// When the first stop signal came (0: none yet); written in the handlers alone, so lock-free.
using StopSignalClock = std::atomic<std::int64_t>;
static_assert(StopSignalClock::is_always_lock_free, "a signal handler may use only a lock-free atomic");

/// In a stop signal's handler: true when this signal is a new request (the first, or one that came
/// after the repeat window), false when it repeats the first. The two copies of one request may be
/// handled at once on two threads (a signal goes to any thread of an OpenMP run): one
/// compare-and-swap decides which is the first.
inline bool stop_signal_is_new_request(StopSignalClock& first_ns) noexcept {
  const std::int64_t now = monotonic_time_ns();
  std::int64_t first = 0;
  if (first_ns.compare_exchange_strong(first, now)) return true;  // (else `first` is the first's time)
  return now - first >= stop_signal_repeat_window_ns;
}

}  // namespace silo::app
