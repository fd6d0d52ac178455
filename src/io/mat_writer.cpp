// MAT v5 output in constant memory: the format's elements written by hand, the rows spilled to an unlinked
// file until each variable's length is known. See mat_writer.h.
#include "lpvfe/io/mat_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "quoted_text.h"

namespace lpvfe::io {
namespace {

// Data types and the array class of the MAT v5 format (MathWorks, "MAT-File Format", tables 1-1 and 1-3).
constexpr std::uint32_t kMiInt8 = 1, kMiInt32 = 5, kMiUint32 = 6, kMiDouble = 9, kMiMatrix = 14;
constexpr std::uint32_t kMxDoubleClass = 6;

std::string osReason(int error) { return std::error_code(error, std::generic_category()).message(); }

void put32(std::ostream& out, std::uint32_t value) { out.write(reinterpret_cast<const char*>(&value), sizeof value); }
void putTag(std::ostream& out, std::uint32_t type, std::uint32_t bytes) {
  put32(out, type);
  put32(out, bytes);
}
std::size_t paddedTo8(std::size_t bytes) { return (bytes + 7u) / 8u * 8u; }
// Bytes of the name sub-element: 8 in the small element format (at most 4 characters), else tag + padding.
std::size_t nameElementBytes(const std::string& name) { return name.size() <= 4 ? 8u : 8u + paddedTo8(name.size()); }

// The 128-byte header: descriptive text padded with spaces, subsystem data offset 0, version 0x0100 and
// the endian indicator ('M' << 8 | 'I', read back as "IM" or "MI" to tell the byte order).
void writeHeader(std::ostream& out) {
  std::string text = "MATLAB 5.0 MAT-file, written by lpvfe: N x 1 real double columns";
  text.resize(116, ' ');
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  const char subsystem[8] = {};
  out.write(subsystem, sizeof subsystem);
  const std::uint16_t version = 0x0100, endian = static_cast<std::uint16_t>(('M' << 8) | 'I');
  out.write(reinterpret_cast<const char*>(&version), sizeof version);
  out.write(reinterpret_cast<const char*>(&endian), sizeof endian);
}

void writeFully(int fd, const void* data, std::size_t bytes, const std::string& path) {
  const char* at = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t written = ::write(fd, at, bytes);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      throw std::runtime_error("cannot write '" + path + "': spilling rows beside it failed: " +
                               osReason(written < 0 ? errno : ENOSPC));
    }
    at += written;
    bytes -= static_cast<std::size_t>(written);
  }
}

void readFully(int fd, void* data, std::size_t bytes, off_t offset, const std::string& path) {
  char* at = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t got = ::pread(fd, at, bytes, offset);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      throw std::runtime_error("cannot write '" + path + "': reading its spilled rows back failed: " +
                               (got < 0 ? osReason(errno) : std::string("the spill file is shorter than written")));
    }
    at += got;
    offset += got;
    bytes -= static_cast<std::size_t>(got);
  }
}

bool isMatlabIdentifier(const std::string& name) {
  if (name.empty() || name.size() > 63 || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

}  // namespace

void checkMatVariableNames(const std::vector<std::string>& names, const std::string& path) {
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (!isMatlabIdentifier(name)) {
      throw InputError("cannot write '" + path + "': column name " + inQuotes(name) +
                       " is not a valid MATLAB variable name (a letter, then letters, digits or '_', at most 63)");
    }
    if (!seen.insert(name).second) throw InputError("cannot write '" + path + "': column name " + inQuotes(name) + " appears twice");
  }
}

void writeMatColumns(std::ostream& out, const std::string& path, const std::vector<std::string>& names, std::size_t rows,
                     const std::function<void(std::size_t column, std::ostream& out)>& column_data) {
  checkMatVariableNames(names, path);
  if (rows > MatFileWriter::kMaxRows) {
    std::ostringstream message;
    message << "cannot write '" << path << "': " << rows << " rows do not fit a MAT v5 variable (at most "
            << MatFileWriter::kMaxRows << ", 4 GiB); write a .csv";
    throw InputError(message.str());
  }
  writeHeader(out);
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string& name = names[c];
    const std::size_t data_bytes = rows * sizeof(double);
    // flags (16) + dimensions (16) + name + the real part's tag (8) + its data
    putTag(out, kMiMatrix, static_cast<std::uint32_t>(16u + 16u + nameElementBytes(name) + 8u + data_bytes));
    putTag(out, kMiUint32, 8);
    put32(out, kMxDoubleClass);  // class in the low byte; the complex, global and logical flags clear
    put32(out, 0);
    putTag(out, kMiInt32, 8);
    put32(out, static_cast<std::uint32_t>(rows));
    put32(out, 1);
    if (name.size() <= 4) {
      // small data element: the byte count in the upper 16 bits of the type word, the data in the next 4
      put32(out, kMiInt8 | static_cast<std::uint32_t>(name.size()) << 16);
      char bytes[4] = {};
      std::memcpy(bytes, name.data(), name.size());
      out.write(bytes, sizeof bytes);
    } else {
      putTag(out, kMiInt8, static_cast<std::uint32_t>(name.size()));
      std::string padded = name;
      padded.resize(paddedTo8(name.size()), '\0');
      out.write(padded.data(), static_cast<std::streamsize>(padded.size()));
    }
    putTag(out, kMiDouble, static_cast<std::uint32_t>(data_bytes));
    const std::streampos start = out.tellp();
    column_data(c, out);
    if (start != std::streampos(-1) && out.tellp() != std::streampos(-1) &&
        static_cast<std::size_t>(out.tellp() - start) != data_bytes) {
      throw std::logic_error("writeMatColumns: column data of the wrong length");
    }
  }
}

MatFileWriter::MatFileWriter(std::string path) : path_(std::move(path)) {}

MatFileWriter::~MatFileWriter() {
  if (spill_ >= 0) ::close(spill_);
}

void MatFileWriter::begin(const std::vector<std::string>& names) {
  checkMatVariableNames(names, path_);
  names_ = names;
  block_.assign(names_.size() * kBlockRows, 0.0);
  block_rows_ = rows_ = blocks_spilled_ = 0;
  if (spill_ >= 0) ::close(spill_);
  // In the output's directory (the disk the output needs anyway), unlinked at once: never left behind.
  std::filesystem::path directory = std::filesystem::path(path_).parent_path();
  if (directory.empty()) directory = ".";
  std::string pattern = (directory / ".lpvfe-mat-spill-XXXXXX").string();
  spill_ = ::mkstemp(pattern.data());
  if (spill_ < 0) throw std::runtime_error("cannot write '" + path_ + "': creating a spill file beside it failed: " + osReason(errno));
  ::unlink(pattern.c_str());
}

void MatFileWriter::row(const double* values) {
  if (rows_ >= kMaxRows) {
    std::ostringstream message;
    message << "cannot write '" << path_ << "': more than " << kMaxRows << " rows do not fit a MAT v5 variable (4 GiB); write a .csv";
    throw InputError(message.str());
  }
  for (std::size_t c = 0; c < names_.size(); ++c) block_[c * kBlockRows + block_rows_] = values[c];
  ++rows_;
  if (++block_rows_ == kBlockRows) spillBlock();
}

void MatFileWriter::spillBlock() {
  writeFully(spill_, block_.data(), block_.size() * sizeof(double), path_);
  ++blocks_spilled_;
  block_rows_ = 0;
}

void MatFileWriter::finish() {
  if (spill_ < 0) throw std::logic_error("MatFileWriter::finish before begin");
  std::vector<double> chunk(kBlockRows);
  const std::size_t block_bytes = names_.size() * kBlockRows * sizeof(double);
  writeFileAtomically(path_, [&](std::ostream& out) {
    writeMatColumns(out, path_, names_, rows_, [&](std::size_t c, std::ostream& column_out) {
      for (std::size_t b = 0; b < blocks_spilled_; ++b) {
        readFully(spill_, chunk.data(), kBlockRows * sizeof(double),
                  static_cast<off_t>(b * block_bytes + c * kBlockRows * sizeof(double)), path_);
        column_out.write(reinterpret_cast<const char*>(chunk.data()), static_cast<std::streamsize>(kBlockRows * sizeof(double)));
      }
      column_out.write(reinterpret_cast<const char*>(block_.data() + c * kBlockRows),
                       static_cast<std::streamsize>(block_rows_ * sizeof(double)));
    });
  });
}

}  // namespace lpvfe::io
