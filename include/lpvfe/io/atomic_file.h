#pragma once
// Atomic file replacement: every file the tool writes (time series, gains, reports) goes through here, so a
// crash, a full disk or a throwing writer never leaves a half-written file under the final name, and a
// reader (a user's script polling the output directory) sees either the old file or the complete new one.
//
// How: write to a fresh temporary file in the SAME directory (a rename is only atomic within one file
// system) through a file descriptor whose every write(2), the fsync(2) and the close(2) are checked, then
// rename(2) it over the target. On any failure the temporary is removed and nothing is left behind.
//
// Errors:
//   - the target's directory does not exist, is not a directory or cannot be written (permissions, a
//     read-only file system), or the target is itself a directory: lpvfe::InputError naming it (the user
//     gave a bad output path, CLI exit code 2);
//   - an I/O failure while writing, flushing, closing or renaming (a full disk: ENOSPC, a quota, an I/O
//     error): std::runtime_error "cannot write 'PATH': <what> failed: <the OS's reason>" (CLI exit code 1);
//   - an exception thrown by the writer callback propagates unchanged (after the clean-up).
//
// Test seam (kFailWritesAfterVariable): with LPVFE_FAIL_WRITES_AFTER_BYTES=N in the environment, the
// temporary file behaves like one on a disk that fills up after N bytes: writeFileAtomically's write(2)
// fails with ENOSPC past N bytes, and for replaceFileAtomically (a library writes the file by name, which
// may not check its own writes: matio 1.5 does not) the file is cut to N bytes before it is verified, as a
// full disk leaves it. It lets the tests prove that no command reports success over a truncated output;
// it costs one getenv per file.
#include <functional>
#include <ostream>
#include <string>

namespace lpvfe::io {

inline constexpr const char* kFailWritesAfterVariable = "LPVFE_FAIL_WRITES_AFTER_BYTES";

// What a finished write survives. Both are atomic: a reader never sees a half-written file under the name.
enum class Durability {
  // The data and the rename are fsync'ed: after a power cut the file is the old one or the whole new one.
  kPowerLoss,
  // No fsync: a crash or kill of the process cannot tear the file, but a power cut or kernel crash within
  // the file system's commit interval may leave it empty or short. Only for files whose reader detects that
  // and makes them again: a campaign's per-case records, which `--resume` parses and reruns when they do
  // not parse (three fsyncs per record were 3 ms each here, a fifth of a short case, and serialised the
  // workers on the file system's journal).
  kProcessCrash,
};

// Writes `path` atomically with `writer` filling a binary-mode std::ostream (no newline translation).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         Durability durability = Durability::kPowerLoss);

// For libraries that insist on opening the file themselves by name (matio): `writer` must create and fully
// write the file named by its argument (a temporary path in the target's directory) and throw on failure;
// `verify` (if given) then reads it back and throws if it is not complete; it is then fsync'ed and renamed
// over `path`. The temporary already exists (empty) when `writer` is called.
void replaceFileAtomically(const std::string& path, const std::function<void(const std::string& temporary_path)>& writer,
                           const std::function<void(const std::string& temporary_path)>& verify = {});

}  // namespace lpvfe::io
