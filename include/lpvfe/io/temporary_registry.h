#pragma once
// The temporary files a command has open (io/atomic_file.h), so that SIGINT and SIGTERM do not leave them
// behind (a killed `simulate` used to leave hidden temporaries of 40-170 MB), and the clean-up of the
// temporaries an earlier, killed run left (SIGKILL, a power cut): those lpvfe made, recognised by their
// name, next to the output being written again.
//
// Signals: installSignalCleanup() sets handlers for SIGINT and SIGTERM that unlink every registered path
// (unlink(2) is async-signal-safe; the paths live in a fixed table, so the handler neither allocates nor
// locks) and end the process with _exit(128 + signal): 130 for SIGINT, 143 for SIGTERM, as a shell
// reports a killed command. A table of kMaxTemporaries paths of up to kMaxPathBytes: a command writes its
// outputs one after another (a staged set holds a few at once); a path that does not fit is not
// registered (it is still removed on every other failure path).
//
// Stale temporaries: names made by atomic_file.h (".<name>.tmp-<pid>-<n>") and by report/staged_directory.h
// (".<name>.partial-<pid>-<n>", ".<name>.previous-<pid>-<n>"), whose process <pid> no longer exists.
// A process that does exist (a parallel run into the same directory, or an unrelated process that got the
// pid) keeps its files.
#include <cstddef>
#include <filesystem>
#include <string>

namespace lpvfe::io {

inline constexpr std::size_t kMaxTemporaries = 64;
inline constexpr std::size_t kMaxPathBytes = 1024;

void installSignalCleanup();
void registerTemporary(const std::string& path);
void unregisterTemporary(const std::string& path);

// Removes, in `directory`, the stale temporaries of output `name` (see above): files for the kind "tmp",
// directory trees for "partial" and "previous". Returns how many were removed; never throws.
std::size_t removeStaleTemporaries(const std::filesystem::path& directory, const std::string& name, const std::string& kind);

}  // namespace lpvfe::io
