// Atomic file replacement: temporary file in the target's directory + fsync + rename. See atomic_file.h.
#include "lpvfe/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <system_error>

#include "lpvfe/error.h"
#include "lpvfe/io/output_transaction.h"
#include "lpvfe/io/temporary_registry.h"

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

// The test seam (atomic_file.h): the byte count after which the "disk" is full, or the largest count.
std::size_t simulatedDiskLimit() {
  const char* text = std::getenv(kFailWritesAfterVariable);
  std::size_t limit = std::numeric_limits<std::size_t>::max();
  if (text == nullptr || *text == '\0') return limit;
  const char* end = text + std::strlen(text);
  const auto result = std::from_chars(text, end, limit);
  if (result.ec != std::errc() || result.ptr != end) {
    throw std::invalid_argument(std::string(kFailWritesAfterVariable) + " must be a byte count, got '" + text + "'");
  }
  return limit;
}

// A std::streambuf over a file descriptor that checks every write(2) and keeps the first failure's errno,
// so the caller can report the OS's reason (std::ofstream loses it: errno after a failed flush is
// whatever the last library call left).
class DescriptorBuffer : public std::streambuf {
 public:
  DescriptorBuffer(int fd, std::size_t limit) : fd_(fd), limit_(limit) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  DescriptorBuffer(const DescriptorBuffer&) = delete;
  DescriptorBuffer& operator=(const DescriptorBuffer&) = delete;
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* data, std::streamsize count) override {
    // Large blocks bypass the buffer; small ones are copied into it.
    if (count >= static_cast<std::streamsize>(buffer_.size())) {
      if (!drain() || !writeAll(data, static_cast<std::size_t>(count))) return 0;
      return count;
    }
    return std::streambuf::xsputn(data, count);
  }

 private:
  bool drain() {
    const auto pending = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0 && writeAll(buffer_.data(), pending);
  }
  bool writeAll(const char* data, std::size_t size) {
    while (size > 0) {
      std::size_t chunk = size;
      if (written_ + chunk > limit_) chunk = limit_ - written_;  // the seam: the disk fills up here
      if (chunk == 0) {
        error_ = ENOSPC;
        return false;
      }
      const ssize_t done = ::write(fd_, data, chunk);
      if (done < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      written_ += static_cast<std::size_t>(done);
      data += done;
      size -= static_cast<std::size_t>(done);
    }
    return true;
  }

  int fd_;
  std::size_t limit_;
  std::size_t written_ = 0;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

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
    if (committed_) return;
    ::unlink(path_.c_str());
    unregisterTemporary(path_);
  }
  const std::string& path() const { return path_; }

  // fsync the data (so the rename cannot expose an empty file after a power cut), then rename.
  // `data_synced`: the caller already fsync'ed it through its own descriptor.
  void commit(Durability durability, bool data_synced) {
    const bool durable = durability == Durability::kPowerLoss;
    if (durable && !data_synced) syncData();
    if (OutputTransaction* transaction = OutputTransaction::current()) {
      transaction->adopt(path_, target_);  // renamed with the others at its commit, or removed
      committed_ = true;
      return;
    }
    if (std::rename(path_.c_str(), target_.c_str()) != 0) {
      throw std::runtime_error("cannot write '" + target_ + "': renaming the temporary file '" + path_ +
                               "' onto it failed: " + osMessage(errno));
    }
    committed_ = true;
    unregisterTemporary(path_);
    if (!durable) return;
    // Make the rename itself durable. Best effort: some file systems refuse fsync on a directory.
    const int directory_fd = ::open(directoryOf(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (directory_fd >= 0) {
      ::fsync(directory_fd);
      ::close(directory_fd);
    }
  }

 private:
  void syncData() const {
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
  }

  // A hidden name next to the target, unique per process and call; O_EXCL guarantees we never clobber a
  // file we did not create. Mode 0666 lets the umask decide the final permissions, as for any new file.
  void create() {
    static std::atomic<unsigned long> counter{0};
    const fs::path target(target_);
    const fs::path directory = directoryOf(target_);
    removeStaleTemporaries(directory, target.filename().string(), "tmp");  // a killed earlier run's
    for (int attempt = 0; attempt < 100; ++attempt) {
      // Appended piece by piece: GCC 12 gives a false -Wrestrict on a chain of `"." + std::string`.
      std::string leaf = ".";
      leaf += target.filename().string();
      leaf += ".tmp-";
      leaf += std::to_string(::getpid());
      leaf += '-';
      leaf += std::to_string(counter++);
      const std::string name = (directory / leaf).string();
      // Registered before it exists, so that a signal between the two cannot leave it behind.
      registerTemporary(name);
      const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        ::close(fd);
        path_ = name;
        return;
      }
      const int error_number = errno;
      unregisterTemporary(name);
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

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer, Durability durability) {
  checkTarget(path);
  const std::size_t limit = simulatedDiskLimit();
  TemporaryFile temporary(path);
  {
    const int fd = ::open(temporary.path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) {
      throw std::runtime_error("cannot write '" + path + "': opening the temporary file '" + temporary.path() +
                               "' failed: " + osMessage(errno));
    }
    // Closes the descriptor on every path; the checked close below is the one that counts.
    struct Closer {
      int fd;
      bool open = true;
      ~Closer() {
        if (open) ::close(fd);
      }
    } closer{fd};
    DescriptorBuffer buffer(fd, limit);
    std::ostream out(&buffer);
    writer(out);
    out.flush();
    if (buffer.error() != 0 || !out) {
      throw std::runtime_error("cannot write '" + path + "': writing failed: " + osMessage(buffer.error()));
    }
    if (durability == Durability::kPowerLoss && ::fsync(fd) != 0) {
      throw std::runtime_error("cannot write '" + path + "': fsync failed: " + osMessage(errno));
    }
    closer.open = false;
    // close(2) can report a deferred write error (NFS, some FUSE file systems): it must be checked.
    if (::close(fd) != 0) throw std::runtime_error("cannot write '" + path + "': closing failed: " + osMessage(errno));
  }
  temporary.commit(durability, /*data_synced=*/true);
}

void replaceFileAtomically(const std::string& path, const std::function<void(const std::string& temporary_path)>& writer,
                           const std::function<void(const std::string& temporary_path)>& verify) {
  checkTarget(path);
  const std::size_t limit = simulatedDiskLimit();
  TemporaryFile temporary(path);
  writer(temporary.path());
  std::error_code error;
  const auto size = std::filesystem::file_size(temporary.path(), error);
  if (!error && size > limit) std::filesystem::resize_file(temporary.path(), limit);  // the seam
  if (verify) verify(temporary.path());
  temporary.commit(Durability::kPowerLoss, /*data_synced=*/false);
}

}  // namespace lpvfe::io
