// Atomic file replacement: temporary file in the target's directory + fsync + rename. See atomic_file.h.
#include "lpvfe/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "lpvfe/error.h"

namespace lpvfe::io {
namespace {

namespace fs = std::filesystem;

// std::strerror is not thread-safe; the generic category's message is.
std::string osMessage(int error_number) {
  if (error_number == 0) return "unknown I/O error";
  return std::error_code(error_number, std::generic_category()).message();
}

fs::path directoryOf(const std::string& path) {
  fs::path directory = fs::path(path).parent_path();
  return directory.empty() ? fs::path(".") : directory;
}

// The checks a user can act on (a wrong --out path) come first and are InputErrors; what is left to fail
// afterwards is the machine (disk full, I/O error): std::runtime_error.
void checkTarget(const std::string& path) {
  if (path.empty()) throw InputError("cannot write a file with an empty name");
  const fs::path target(path);
  if (!target.has_filename()) {
    throw InputError("cannot write '" + path + "': the path names a directory, not a file");
  }
  const fs::path directory = directoryOf(path);
  std::error_code error;
  const fs::file_status directory_status = fs::status(directory, error);
  if (!fs::exists(directory_status)) {
    throw InputError("cannot write '" + path + "': directory '" + directory.string() + "' does not exist");
  }
  if (!fs::is_directory(directory_status)) {
    throw InputError("cannot write '" + path + "': '" + directory.string() + "' is not a directory");
  }
  if (fs::is_directory(fs::status(target, error))) {
    throw InputError("cannot write '" + path + "': it is an existing directory");
  }
}

// Owns the temporary file: removes it unless it has been renamed onto the target.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& target) : target_(target) { create(); }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!committed_) ::unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }

  // fsync the data (so the rename cannot expose an empty file after a power cut), then rename.
  void commit() {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      throw std::runtime_error("cannot write '" + target_ + "': reopening the temporary file failed: " +
                               osMessage(errno));
    }
    if (::fsync(fd) != 0) {
      const int error_number = errno;
      ::close(fd);
      throw std::runtime_error("cannot write '" + target_ + "': fsync failed: " + osMessage(error_number));
    }
    ::close(fd);
    if (std::rename(path_.c_str(), target_.c_str()) != 0) {
      throw std::runtime_error("cannot write '" + target_ + "': renaming the temporary file '" + path_ +
                               "' onto it failed: " + osMessage(errno));
    }
    committed_ = true;
    // Make the rename itself durable. Best effort: some file systems refuse fsync on a directory.
    const int directory_fd = ::open(directoryOf(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (directory_fd >= 0) {
      ::fsync(directory_fd);
      ::close(directory_fd);
    }
  }

 private:
  // A hidden name next to the target, unique per process and call; O_EXCL guarantees we never clobber a
  // file we did not create. Mode 0666 lets the umask decide the final permissions, as for any new file.
  void create() {
    static std::atomic<unsigned long> counter{0};
    const fs::path target(target_);
    const fs::path directory = directoryOf(target_);
    for (int attempt = 0; attempt < 100; ++attempt) {
      // Appended piece by piece: GCC 12 gives a false -Wrestrict on a chain of `"." + std::string`.
      std::string leaf = ".";
      leaf += target.filename().string();
      leaf += ".tmp-";
      leaf += std::to_string(::getpid());
      leaf += '-';
      leaf += std::to_string(counter++);
      const std::string name = (directory / leaf).string();
      const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        ::close(fd);
        path_ = name;
        return;
      }
      const int error_number = errno;
      if (error_number == EEXIST) continue;
      if (error_number == EACCES || error_number == EPERM || error_number == EROFS || error_number == ENOENT ||
          error_number == ENOTDIR) {
        throw InputError("cannot write '" + target_ + "': directory '" + directory.string() +
                         "' is not writable (" + osMessage(error_number) + ")");
      }
      throw std::runtime_error("cannot write '" + target_ + "': creating a temporary file in '" +
                               directory.string() + "' failed: " + osMessage(error_number));
    }
    throw std::runtime_error("cannot write '" + target_ + "': no free temporary file name in '" +
                             directory.string() + "'");
  }

  std::string target_;
  std::string path_;
  bool committed_ = false;
};

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  checkTarget(path);
  TemporaryFile temporary(path);
  {
    std::ofstream out(temporary.path(), std::ios::binary | std::ios::trunc);
    if (!out) {
      throw std::runtime_error("cannot write '" + path + "': opening the temporary file '" + temporary.path() +
                               "' failed: " + osMessage(errno));
    }
    errno = 0;
    writer(out);
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + path + "': " + osMessage(errno));
    out.close();
    if (out.fail()) throw std::runtime_error("cannot write '" + path + "': closing failed: " + osMessage(errno));
  }
  temporary.commit();
}

void replaceFileAtomically(const std::string& path,
                           const std::function<void(const std::string& temporary_path)>& writer) {
  checkTarget(path);
  TemporaryFile temporary(path);
  writer(temporary.path());
  temporary.commit();
}

}  // namespace lpvfe::io
