#pragma once
// Helpers shared by the io tests: a per-test temporary directory, file writing, and catching an InputError
// to assert on its message text.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/error.h"
#include "lpvfe/io/data_directory.h"
#include "lpvfe/io/row_source.h"

namespace lpvfe::io::testing {

// A fresh directory under the system temporary directory, removed with everything in it at scope exit.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    static std::atomic<int> counter{0};
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string leaf = "lpvfe-io-test-";
    leaf += std::to_string(::getpid());
    leaf += '-';
    leaf += std::to_string(counter++);
    if (test != nullptr) {
      leaf += '-';
      leaf += test->name();  // "Suite/Case" for parameterised tests: keep it one path component
      for (char& c : leaf) c = (c == '/') ? '_' : c;
    }
    path_ = std::filesystem::temp_directory_path() / leaf;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Number of directory entries (to check that no temporary file is left behind).
  std::size_t entryCount() const {
    std::size_t count = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(path_)) ++count;
    return count;
  }

 private:
  std::filesystem::path path_;
};

// For a test that changes where built-in names are looked up: LPVFE_DATA_DIR unset and the default data
// directory set to `default_directory` for the guard's lifetime, both restored after (the environment to its
// value, the default to none).
class ScopedDataDirectories {
 public:
  explicit ScopedDataDirectories(const std::string& default_directory) {
    if (const char* value = std::getenv("LPVFE_DATA_DIR")) saved_environment_ = value;
    ::unsetenv("LPVFE_DATA_DIR");
    setDataDirectory(default_directory);
  }
  ScopedDataDirectories(const ScopedDataDirectories&) = delete;
  ScopedDataDirectories& operator=(const ScopedDataDirectories&) = delete;
  ~ScopedDataDirectories() {
    if (saved_environment_) {
      ::setenv("LPVFE_DATA_DIR", saved_environment_->c_str(), 1);
    } else {
      ::unsetenv("LPVFE_DATA_DIR");
    }
    setDataDirectory("");
  }

 private:
  std::optional<std::string> saved_environment_;
};

inline std::string writeText(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The message of the InputError `action` throws; a test failure (and "") if it throws nothing or
// something else.
template <class Action>
std::string inputErrorMessage(Action&& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  } catch (const std::exception& error) {
    ADD_FAILURE() << "expected lpvfe::InputError, got another exception: " << error.what();
    return "";
  }
  ADD_FAILURE() << "expected lpvfe::InputError, nothing was thrown";
  return "";
}

// Every row a source gives, in order.
inline std::vector<std::vector<double>> readAllRows(RowSource& rows) {
  std::vector<std::vector<double>> out;
  std::vector<double> row(rows.names().size());
  while (rows.next(row.data())) out.push_back(row);
  return out;
}

}  // namespace lpvfe::io::testing
