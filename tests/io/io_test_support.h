#pragma once
// Helpers shared by the io tests: a per-test temporary directory, file writing, and catching an InputError
// to assert on its message text.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "lpvfe/error.h"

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

}  // namespace lpvfe::io::testing
