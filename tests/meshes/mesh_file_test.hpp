// What the mesh file tests share: a fresh folder per test and reading a file back whole.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <system_error>

namespace silo::testing {

/// A fresh directory per test (tests may run in parallel under ctest -j), removed afterwards.
class MeshFileTest : public ::testing::Test {
protected:
  void SetUp() override {
    std::random_device seed;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ =
        std::filesystem::temp_directory_path() / ("silo_test_" + std::string(info->test_suite_name()) + "_" +
                                                  std::string(info->name()) + "_" + std::to_string(seed()));
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(directory_, ignored);
  }
  std::string path(const std::string& name) const { return (directory_ / name).string(); }
  std::string write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }

private:
  std::filesystem::path directory_;
};

/// The whole file, byte for byte.
inline std::string read_file_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace silo::testing
