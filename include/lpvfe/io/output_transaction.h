#pragma once
// A set of output files that appear together or not at all (`identify -o D --fit-csv F`, `analyze --out
// DIR`, `codegen -o DIR`): while an OutputTransaction is alive on a thread, every atomic write of that thread
// (io/atomic_file.h) is written, checked and fsync'ed to its temporary file as usual but not renamed onto its
// target; commit() renames them all, in the order written. Without commit() (an exception, a failed write,
// a refused input) the destructor removes the temporaries and the directories createDirectories() made,
// so nothing new remains: no file, no empty directory. The temporaries stay registered for SIGINT/SIGTERM
// (io/temporary_registry.h) until renamed.
//
// The renames of commit() are not one atomic step: a rename within a directory fails only on an I/O error
// or a concurrent change of the directory, and then the files renamed before it stay (reported, exit 1).
// Transactions nest (the innermost one collects); a nested one's commit() renames its own files.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace lpvfe::io {

class OutputTransaction {
 public:
  OutputTransaction();
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  // Creates `directory` and its missing parents, remembered for the roll-back. InputError naming the path
  // when a part of it exists and is not a directory, or it cannot be created.
  void createDirectories(const std::filesystem::path& directory);
  void commit();

  // The innermost transaction of this thread, or nullptr (used by io/atomic_file.h).
  static OutputTransaction* current();
  // Takes over a complete, fsync'ed temporary file that is to become `target` at commit().
  void adopt(std::string temporary, std::string target);

 private:
  OutputTransaction* outer_;
  std::vector<std::pair<std::string, std::string>> files_;  // temporary, target
  std::vector<std::filesystem::path> created_;             // outermost first
  bool committed_ = false;
};

}  // namespace lpvfe::io
