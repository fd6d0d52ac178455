// Temporaries removed on SIGINT/SIGTERM, and stale ones on the next run. See temporary_registry.h.
#include "lpvfe/io/temporary_registry.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <system_error>

namespace lpvfe::io {
namespace {

// A slot is claimed (0 -> 1) by the writer, filled, then published (1 -> 2); the handler unlinks published
// slots only, so it never reads a half-written path.
struct Slot {
  std::atomic<int> state{0};
  std::array<char, kMaxPathBytes> path{};
};
std::array<Slot, kMaxTemporaries> slots;

extern "C" void removeTemporariesAndExit(int signal_number) {
  for (Slot& slot : slots) {
    if (slot.state.load() == 2) ::unlink(slot.path.data());
  }
  ::_exit(128 + signal_number);
}

bool processExists(long pid) {
  if (pid <= 0) return true;  // not a pid we made: keep the file
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

void installSignalCleanup() {
  struct sigaction action {};
  action.sa_handler = &removeTemporariesAndExit;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

void registerTemporary(const std::string& path) {
  if (path.size() >= kMaxPathBytes) return;
  for (Slot& slot : slots) {
    int expected = 0;
    if (!slot.state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(slot.path.data(), path.c_str(), path.size() + 1);
    slot.state.store(2);
    return;
  }
}

void unregisterTemporary(const std::string& path) {
  for (Slot& slot : slots) {
    if (slot.state.load() == 2 && path == slot.path.data()) {
      slot.state.store(0);
      return;
    }
  }
}

std::size_t removeStaleTemporaries(const std::filesystem::path& directory, const std::string& name, const std::string& kind) {
  namespace fs = std::filesystem;
  const std::string prefix = "." + name + "." + kind + "-";
  std::size_t removed = 0;
  std::error_code error;
  for (fs::directory_iterator it(directory.empty() ? fs::path(".") : directory, error), end; !error && it != end; it.increment(error)) {
    const std::string leaf = it->path().filename().string();
    if (!leaf.starts_with(prefix)) continue;
    // <pid>-<n>, digits only: nothing else is ours.
    const char* first = leaf.data() + prefix.size();
    const char* last = leaf.data() + leaf.size();
    long pid = 0;
    unsigned long counter = 0;
    const auto pid_end = std::from_chars(first, last, pid);
    if (pid_end.ec != std::errc() || pid_end.ptr == last || *pid_end.ptr != '-') continue;
    const auto counter_end = std::from_chars(pid_end.ptr + 1, last, counter);
    if (counter_end.ec != std::errc() || counter_end.ptr != last || processExists(pid)) continue;
    std::error_code ignored;
    const bool directory_kind = kind != "tmp";
    if (directory_kind ? fs::is_directory(it->symlink_status(ignored)) : fs::is_regular_file(it->symlink_status(ignored))) {
      if (directory_kind ? fs::remove_all(it->path(), ignored) > 0 : fs::remove(it->path(), ignored)) ++removed;
    }
  }
  return removed;
}

}  // namespace lpvfe::io
