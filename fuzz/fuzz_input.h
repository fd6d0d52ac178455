#pragma once
// Shared by the libFuzzer harnesses (docs/fuzzing.md): the readers under test take paths, so each input is
// written to a file of this process, in a directory laid out like the source tree where a reader resolves
// other files relative to the one it reads (a campaign names ../scenarios/...), and the reader is called.
//
// The contract a harness checks: a reader either returns or throws lpvfe::InputError (the CLI's exit 2 with
// a message naming the file and key). Any other exception, a crash or a sanitizer report is a finding.
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <fcntl.h>
#include <unistd.h>

#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"

namespace lpvfe::fuzz {

// The work directory's path for the exit handler, in storage that is never destroyed: a function registered
// with atexit while a static is being initialised runs after that static's destructor.
inline char work_directory_for_exit[4096] = {};

inline void removeWorkDirectory() {
  std::error_code ignored;
  std::filesystem::remove_all(work_directory_for_exit, ignored);
}

// A private directory mirroring `subdirectories` of the source tree by symlinks, so that relative references
// in the fuzzed file resolve as they would beside the shipped files.
inline const std::filesystem::path& workDirectory() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    // In memory where possible: every execution rewrites the input, and on ext4 a file truncated and
    // rewritten is flushed at close (auto_da_alloc), which took a third of a campaign execution's time.
    std::error_code no_shm;
    const fs::path base = std::getenv("TMPDIR") == nullptr && fs::is_directory("/dev/shm", no_shm)
                              ? fs::path("/dev/shm")
                              : fs::temp_directory_path();
    const fs::path d = base / ("lpvfe-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    for (const char* sub : {"scenarios", "vehicles", "designs", "campaigns"}) {
      const fs::path source = fs::path(LPVFE_SOURCE_DIR) / sub;
      fs::create_directories(d / sub);
      for (const auto& entry : fs::recursive_directory_iterator(source)) {
        const fs::path target = d / sub / fs::relative(entry.path(), source);
        if (entry.is_directory()) {
          fs::create_directories(target);
        } else if (!fs::exists(fs::symlink_status(target))) {
          fs::create_symlink(entry.path(), target);
        }
      }
    }
    io::setDataDirectory(LPVFE_SOURCE_DIR);  // built-in vehicle names resolve to the shipped files
    const std::string text = d.string();
    if (text.size() < sizeof work_directory_for_exit) {
      std::memcpy(work_directory_for_exit, text.c_str(), text.size() + 1);
      std::atexit(removeWorkDirectory);
    }
    return d;
  }();
  return dir;
}

// Writes the input to `relative` under the work directory and returns its path. Per execution this is one
// open, write and close (no directory walk): the readers under test take paths.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& relative) {
  const std::filesystem::path path = workDirectory() / relative;
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (out == nullptr) {
    // The directory may have been removed by a temporary-file cleaner: recreate it rather than report the
    // harness's own loss as a finding. (The csv run that seemed to lose it after 12 minutes had most likely
    // run out of descriptors, leaked by the reader: now a finding of its own, below.)
    std::error_code ignored;
    std::filesystem::create_directories(path.parent_path(), ignored);
    out = std::fopen(path.c_str(), "wb");
  }
  const bool written = out != nullptr && std::fwrite(data, 1, size, out) == size;
  if (out == nullptr || std::fclose(out) != 0 || !written) {
    std::fprintf(stderr, "fuzz: cannot write %s: %s\n", path.c_str(), std::strerror(errno));
    std::abort();
  }
  return path.string();
}

// The lowest free file descriptor: a reader that leaves a file open raises it.
inline int lowestFreeDescriptor() {
  const int fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fd >= 0) ::close(fd);
  return fd;
}

// Runs `read` on the input: returns normally on success or InputError, aborts (a finding) on anything else,
// and on a reader that leaves a file descriptor open (a long run then fails to write its input with EMFILE,
// far from the cause; a library user reading many files runs out of descriptors).
template <typename Read>
void expectReadOrInputError(Read&& read) {
  static const int free_before = lowestFreeDescriptor();
  try {
    read();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a reader threw something other than lpvfe::InputError: %s\n", e.what());
    std::abort();
  }
  // The descriptor that was free is taken: a leak if it names a file of the work directory (libFuzzer's
  // own thread opens /proc files now and then).
  if (free_before >= 0 && lowestFreeDescriptor() != free_before) {
    char target[4096] = {};
    const std::string link = "/proc/self/fd/" + std::to_string(free_before);
    const ssize_t n = ::readlink(link.c_str(), target, sizeof target - 1);
    const std::string directory = workDirectory().string();
    if (n > 0 && std::string(target, static_cast<std::size_t>(n)).rfind(directory, 0) == 0) {
      std::fprintf(stderr, "fuzz: the reader left file descriptor %d open (%s)\n", free_before, target);
      std::abort();
    }
  }
}

}  // namespace lpvfe::fuzz
