#include "silo/app/manifest.hpp"

#include "silo/app/version.hpp"

#include <ctime>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace silo::app {

namespace fs = std::filesystem;

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);  // POSIX; std::gmtime shares a static buffer between threads
  char text[32];
  const std::size_t length = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return std::string(text, length);
}

RunManifest::RunManifest(std::string command)
    : data_(nlohmann::json::object()), start_(std::chrono::steady_clock::now()) {
  data_["command"] = std::move(command);
  data_["version"] = version();
  data_["git_commit"] = git_commit();
  data_["dem_engine"] = dem_engine();
  data_["start_time"] = iso8601_utc(std::chrono::system_clock::now());
}

void RunManifest::set(const std::string& key, nlohmann::json value) { data_[key] = std::move(value); }

void RunManifest::finish(const fs::path& file) {
  // The steady clock: a change of the system clock during the run does not change the duration.
  const std::chrono::duration<double> wall_clock = std::chrono::steady_clock::now() - start_;
  data_["end_time"] = iso8601_utc(std::chrono::system_clock::now());
  data_["wall_clock_s"] = wall_clock.count();

  // A file name or command line that is not UTF-8 gets U+FFFD instead of failing the dump at
  // the end of a long run.
  const std::string text = data_.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';

  fs::path partial = file;
  partial += ".partial";
  {
    std::ofstream out(partial, std::ios::out | std::ios::trunc | std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw std::runtime_error("cannot write " + partial.string());
  }
  std::error_code ec;
  fs::rename(partial, file, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + partial.string() + " to " + file.string() + ": " +
                             ec.message());
}

}  // namespace silo::app
