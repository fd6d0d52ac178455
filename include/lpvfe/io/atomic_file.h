#pragma once
// Atomic file replacement: every file the tool writes (time series, gains, reports) goes through here, so a
// crash, a full disk or a throwing writer never leaves a half-written file under the final name, and a
// reader (a user's script polling the output directory) sees either the old file or the complete new one.
//
// How: write to a fresh temporary file in the SAME directory (a rename is only atomic within one file
// system), flush and fsync it, check for errors, then rename(2) it over the target. On any failure the
// temporary is removed and nothing is left behind.
//
// Errors:
//   - the target's directory does not exist, is not a directory or cannot be written (permissions, a
//     read-only file system), or the target is itself a directory: lpvfe::InputError naming it (the user
//     gave a bad output path, CLI exit code 2);
//   - an I/O failure while writing, flushing or renaming: std::runtime_error naming the path and the OS
//     error (CLI exit code 1);
//   - an exception thrown by the writer callback propagates unchanged (after the clean-up).
#include <functional>
#include <ostream>
#include <string>

namespace lpvfe::io {

// Writes `path` atomically with `writer` filling a binary-mode std::ostream (no newline translation).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

// For libraries that insist on opening the file themselves by name (matio): `writer` must create and fully
// write the file named by its argument (a temporary path in the target's directory) and throw on failure;
// it is then fsync'ed and renamed over `path`. The temporary already exists (empty) when `writer` is called.
void replaceFileAtomically(const std::string& path, const std::function<void(const std::string& temporary_path)>& writer);

}  // namespace lpvfe::io
