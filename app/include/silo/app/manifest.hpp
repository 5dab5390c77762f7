// manifest.json: what produced the files of an output folder, so that a result can be traced
// back to the binary, the deck and the command that made it.
//
//   { "command": "silo dem cases/x.prm --out runs/x", "version": "0.1.0",
//     "git_commit": "0123456789ab", "start_time": "2026-12-14T17:03:12Z",
//     "end_time": "2026-12-14T17:09:40Z", "wall_clock_s": 388.2, "parameters": {...}, ... }
//
// The caller adds `parameters`, `seed`, `threads`, `case_file`, `outputs` and the results.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <string>

namespace silo::app {

/// `t` as ISO 8601 UTC to the second: "2026-12-14T17:03:12Z".
std::string iso8601_utc(std::chrono::system_clock::time_point t);

class RunManifest {
public:
  /// Records `command`, `version`, `git_commit` and `start_time` (now), and starts the
  /// wall clock.
  explicit RunManifest(std::string command);

  /// Sets (or replaces) one top-level field.
  void set(const std::string& key, nlohmann::json value);
  nlohmann::json& data() { return data_; }
  const nlohmann::json& data() const { return data_; }

  /// Adds `end_time` and `wall_clock_s` (steady clock, seconds since construction) and writes
  /// the manifest as JSON indented by 2 to `file`, through `file`.partial and a rename so that
  /// `file` is either the old or the whole new manifest. May be called again (e.g. once with
  /// the parameters at the start of a run and once at its end). Throws std::runtime_error.
  void finish(const std::filesystem::path& file);

private:
  nlohmann::json data_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace silo::app
