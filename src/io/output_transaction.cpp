// Outputs that appear together or not at all. See output_transaction.h.
#include "lpvfe/io/output_transaction.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "lpvfe/error.h"
#include "lpvfe/io/temporary_registry.h"

namespace lpvfe::io {
namespace {
thread_local OutputTransaction* innermost = nullptr;
}  // namespace

OutputTransaction::OutputTransaction() : outer_(innermost) { innermost = this; }

OutputTransaction::~OutputTransaction() {
  innermost = outer_;
  if (committed_) return;
  for (const auto& [temporary, target] : files_) {
    ::unlink(temporary.c_str());
    unregisterTemporary(temporary);
  }
  std::error_code ignored;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) std::filesystem::remove(*it, ignored);  // only if empty
}

OutputTransaction* OutputTransaction::current() { return innermost; }

void OutputTransaction::adopt(std::string temporary, std::string target) { files_.emplace_back(std::move(temporary), std::move(target)); }

void OutputTransaction::createDirectories(const std::filesystem::path& directory) {
  namespace fs = std::filesystem;
  std::vector<fs::path> missing;
  std::error_code error;
  for (fs::path part = fs::absolute(directory, error).lexically_normal(); !part.empty(); part = part.parent_path()) {
    if (!part.has_filename()) part = part.parent_path();  // "dir/" -> "dir"
    const fs::file_status status = fs::status(part, error);
    if (fs::is_directory(status)) break;
    if (fs::exists(status)) {
      throw InputError("cannot create the directory '" + directory.string() + "': '" + part.string() + "' is not a directory");
    }
    missing.push_back(part);
    if (part == part.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, error) && error) {
      throw InputError("cannot create the directory '" + directory.string() + "': " + it->string() + ": " + error.message());
    }
    created_.push_back(*it);
  }
}

void OutputTransaction::commit() {
  for (const auto& [temporary, target] : files_) {
    if (std::rename(temporary.c_str(), target.c_str()) != 0) {
      const int error_number = errno;
      throw std::runtime_error("cannot write '" + target + "': renaming the temporary file '" + temporary +
                               "' onto it failed: " + std::error_code(error_number, std::generic_category()).message());
    }
    unregisterTemporary(temporary);
  }
  committed_ = true;
}

}  // namespace lpvfe::io
