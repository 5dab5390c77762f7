// Writing a result file whole or not at all.
#pragma once

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <stdexcept>

namespace silo::app {

/// Writes `file` through FILE.partial and a rename, with doubles at full precision: a failed run
/// never leaves a truncated FILE. `write` gets the stream. Throws std::runtime_error.
template <typename Write>
void write_atomically(const std::filesystem::path& file, Write write) {
  const std::filesystem::path partial = file.string() + ".partial";
  {
    std::ofstream out(partial);
    if (!out) throw std::runtime_error("cannot write " + partial.string());
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    write(out);
    if (!out) throw std::runtime_error("error writing " + partial.string());
  }
  std::filesystem::rename(partial, file);
}

}  // namespace silo::app
