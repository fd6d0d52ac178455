// Temporaries removed on SIGINT/SIGTERM, and stale ones on the next run. See temporary_registry.h.
#include "lpvfe/io/temporary_registry.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>
#include <vector>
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
  // Each directory is scanned once per process and kind, its stale entries filed by output name: a command
  // that writes thousands of files into one directory (a campaign's cases/) must not scan it per file.
  static std::mutex mutex;
  static std::map<std::pair<std::string, std::string>, std::map<std::string, std::vector<fs::path>>> scanned;
  const std::lock_guard<std::mutex> lock(mutex);
  const fs::path where = directory.empty() ? fs::path(".") : directory;
  const auto key = std::make_pair(where.string(), kind);
  auto found = scanned.find(key);
  if (found == scanned.end()) {
    found = scanned.emplace(key, std::map<std::string, std::vector<fs::path>>{}).first;
    const std::string marker = "." + kind + "-";
    std::error_code error;
    for (fs::directory_iterator it(where, error), end; !error && it != end; it.increment(error)) {
      // ".<name>.<kind>-<pid>-<n>", digits only in <pid> and <n>: nothing else is ours.
      const std::string leaf = it->path().filename().string();
      const std::size_t at = leaf.rfind(marker);
      if (leaf.size() < 2 || leaf[0] != '.' || at == std::string::npos || at < 2) continue;
      const char* first = leaf.data() + at + marker.size();
      const char* last = leaf.data() + leaf.size();
      long pid = 0;
      unsigned long counter = 0;
      const auto pid_end = std::from_chars(first, last, pid);
      if (pid_end.ec != std::errc() || pid_end.ptr == last || *pid_end.ptr != '-') continue;
      const auto counter_end = std::from_chars(pid_end.ptr + 1, last, counter);
      if (counter_end.ec != std::errc() || counter_end.ptr != last || processExists(pid)) continue;
      found->second[leaf.substr(1, at - 1)].push_back(it->path());
    }
  }
  const auto stale = found->second.find(name);
  if (stale == found->second.end()) return 0;
  std::size_t removed = 0;
  const bool directory_kind = kind != "tmp";
  for (const fs::path& path : stale->second) {
    std::error_code ignored;
    const fs::file_status status = fs::symlink_status(path, ignored);
    if (directory_kind ? !fs::is_directory(status) : !fs::is_regular_file(status)) continue;
    if (directory_kind ? fs::remove_all(path, ignored) > 0 : fs::remove(path, ignored)) ++removed;
  }
  found->second.erase(stale);
  return removed;
}

}  // namespace lpvfe::io
