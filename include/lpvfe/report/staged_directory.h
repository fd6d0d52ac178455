#pragma once
// An output directory that appears complete or not at all (`lpvfe reproduce`, `lpvfe report`).
//
// Everything is written into a fresh hidden sibling of the target (".<name>.partial-<pid>-<n>", on the same
// file system, so the final rename is atomic); commit() moves it into place. Until then the target is
// untouched: after any failure (an exception, a failing stage) the destructor removes the staging directory
// and the target is exactly as before: absent, or the previous complete output.
//
// commit() with an existing target: the target is first renamed aside (".<name>.previous-<pid>-<n>"), the
// staging directory renamed to the target, then the old output removed. Between the two renames the target
// name is briefly absent (POSIX has no atomic directory exchange); if the second rename fails the old output is
// renamed back.
//
// Safety: an existing target is replaced only if it is empty or holds the marker file kMarker that every
// staged directory gets, so a mistyped --out never deletes a user's own directory.
//
// Errors (lpvfe::InputError, naming the directory and the OS reason): the target exists and is not a
// directory, or is a directory lpvfe did not write; its parent cannot be created or written.
#include <filesystem>
#include <string>

namespace lpvfe::report {

class StagedDirectory {
 public:
  static constexpr const char* kMarker = ".lpvfe-output";

  // Creates the target's missing parents and the staging directory (with the marker file).
  explicit StagedDirectory(const std::filesystem::path& target);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& staging() const { return staging_; }  // write here
  const std::filesystem::path& target() const { return target_; }
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace lpvfe::report
