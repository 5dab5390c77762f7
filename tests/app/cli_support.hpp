// What the application tests share: running the `silo` command as a user does, reading what it
// wrote, and a temporary folder per test.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace silo_cli_test {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

inline Result run(const std::string& args) {
  // ctest runs several test processes at once: the log name must be unique across processes.
  static int calls = 0;
  const fs::path log = fs::temp_directory_path() /
                       ("silo_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".log");
  const std::string command = std::string(SILO_EXECUTABLE) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  fs::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

/// Starts `silo ARGS...` in a process group of its own (so that a signal to the group spares the
/// test), its stdout and stderr to `log`; returns its pid, for the test to signal and wait for.
inline pid_t start_in_own_group(const std::vector<std::string>& silo_args, const fs::path& log) {
  std::vector<std::string> args = {SILO_EXECUTABLE};
  args.insert(args.end(), silo_args.begin(), silo_args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (pid > 0) ::setpgid(pid, pid);  // (also here: the group must exist before the test signals it)
  return pid;
}

inline std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Waits, up to a minute, until `file` holds `text` (a run's log naming the phase it has reached).
inline bool wait_for_text(const fs::path& file, const std::string& text) {
  for (int i = 0; i < 1200; ++i, ::usleep(50000))
    if (read(file).find(text) != std::string::npos) return true;
  return false;
}

/// The numeric rows of one of the run's CSV files (comments and the header skipped).
inline std::vector<std::vector<double>> read_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

class SiloCli : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("silo_cli_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace silo_cli_test
