#include "silo/app/output_directory.hpp"

#include <string>
#include <system_error>

namespace silo::app {

namespace fs = std::filesystem;

void prepare_output_directory(const fs::path& dir, bool force) {
  const std::string name = dir.string();
  if (name.empty()) throw OutputDirectoryError("output folder name is empty; choose an --out");

  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);  // follows a symlink to a folder
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw OutputDirectoryError("output folder " + name +
                                 " exists and is not a folder; choose another --out");
    // A directory_iterator that starts at its end means the folder is empty.
    const bool empty = fs::directory_iterator(dir, ec) == fs::directory_iterator();
    if (ec) throw OutputDirectoryError("cannot read output folder " + name + ": " + ec.message());
    if (!empty && !force)
      throw OutputDirectoryError("output folder " + name +
                                 " is not empty; choose another --out or pass --force to overwrite");
    return;
  }

  // Fails, for instance, when a parent is a file or is not writable.
  fs::create_directories(dir, ec);
  if (ec) throw OutputDirectoryError("cannot create output folder " + name + ": " + ec.message());
}

}  // namespace silo::app
