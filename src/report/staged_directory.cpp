#include "lpvfe/report/staged_directory.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

#include "lpvfe/error.h"
#include "lpvfe/io/temporary_registry.h"

namespace lpvfe::report {
namespace {

namespace fs = std::filesystem;

fs::path sibling(const fs::path& target, const std::string& kind) {
  static std::atomic<int> counter{0};
  std::string name = ".";  // built with +=: GCC 12 warns falsely about "." + string&& (-Wrestrict)
  name += target.filename().string();
  name += ".";
  name += kind;
  name += "-";
  name += std::to_string(getpid());
  name += "-";
  name += std::to_string(counter++);
  return target.parent_path() / name;
}

}  // namespace

StagedDirectory::StagedDirectory(const fs::path& target) {
  if (target.empty()) throw InputError("the output directory name is empty");
  target_ = fs::absolute(target).lexically_normal();
  if (!target_.has_filename()) target_ = target_.parent_path();  // "out/paper/" -> "out/paper"
  const std::string name = target.string();
  std::error_code error;
  const fs::file_status status = fs::symlink_status(target_, error);
  if (fs::exists(status)) {
    if (!fs::is_directory(fs::status(target_, error))) {
      throw InputError("output directory '" + name + "' exists and is not a directory");
    }
    if (!fs::is_empty(target_, error) && !fs::exists(target_ / kMarker)) {
      throw InputError("output directory '" + name + "' exists and was not written by lpvfe (no " + kMarker +
                       " in it); it is not replaced: choose another --out or remove it");
    }
  }
  fs::create_directories(target_.parent_path(), error);
  if (error) {
    throw InputError("cannot write the output directory '" + name + "': cannot create " +
                     target_.parent_path().string() + ": " + error.message());
  }
  // What a killed earlier run left beside the target (io/temporary_registry.h); an old output renamed aside
  // is removed only when the target exists again (else it is the only copy).
  io::removeStaleTemporaries(target_.parent_path(), target_.filename().string(), "partial");
  if (fs::exists(target_, error)) io::removeStaleTemporaries(target_.parent_path(), target_.filename().string(), "previous");
  staging_ = sibling(target_, "partial");
  if (!fs::create_directory(staging_, error) || error) {
    throw InputError("cannot write the output directory '" + name + "': cannot create a directory in " +
                     target_.parent_path().string() + ": " + (error ? error.message() : std::string("it exists")));
  }
  std::ofstream marker(staging_ / kMarker);
  marker << "Written by lpvfe; replaced as a whole by the next run that writes here.\n";
  if (!marker) {
    fs::remove_all(staging_, error);
    throw InputError("cannot write the output directory '" + name + "': cannot write in " + target_.parent_path().string());
  }
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void StagedDirectory::commit() {
  std::error_code error;
  fs::path previous;
  if (fs::exists(fs::symlink_status(target_, error))) {
    previous = sibling(target_, "previous");
    fs::rename(target_, previous, error);
    if (error) throw std::runtime_error("cannot replace " + target_.string() + ": " + error.message());
  }
  fs::rename(staging_, target_, error);
  if (error) {
    std::error_code ignored;
    if (!previous.empty()) fs::rename(previous, target_, ignored);
    throw std::runtime_error("cannot move the finished output into " + target_.string() + ": " + error.message());
  }
  committed_ = true;
  if (!previous.empty()) fs::remove_all(previous, error);  // best effort: the new output is in place
}

}  // namespace lpvfe::report
