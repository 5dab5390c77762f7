// The folder a run writes its results into (`silo ... --out DIR`).
//
// A run never deletes anything: it refuses a folder that already holds files unless the user
// passes --force, and even then it only overwrites the files it writes itself, one by one.
#pragma once

#include <filesystem>
#include <stdexcept>

namespace silo::app {

/// The output folder cannot be used: it is not empty (and --force was not given), it is a file,
/// or it cannot be created. what() names the folder and says what to do.
class OutputDirectoryError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Creates `dir` and its missing parents. An existing empty folder is fine; a non-empty one is
/// refused unless `force`, in which case its files are kept and overwritten only as the run
/// writes files of the same names. Throws OutputDirectoryError.
void prepare_output_directory(const std::filesystem::path& dir, bool force);

}  // namespace silo::app
