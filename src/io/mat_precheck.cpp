#include "mat_precheck.h"

#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <sys/types.h>
#include <vector>

#include "lpvfe/error.h"
#include "matio_support.h"
#include "quoted_text.h"

namespace lpvfe::io::detail {
namespace {

// MAT v5 data types (the MAT-file format, "Data Element Format") and array classes used here.
constexpr std::uint32_t miINT8 = 1, miUINT8 = 2, miINT16 = 3, miUINT16 = 4, miINT32 = 5, miUINT32 = 6,
                        miSINGLE = 7, miDOUBLE = 9, miINT64 = 12, miUINT64 = 13, miMATRIX = 14, miCOMPRESSED = 15;
constexpr std::uint32_t mxDOUBLE_CLASS = 6;
constexpr std::uint32_t kComplexFlag = 0x0800;
constexpr std::uint64_t kZlibExpansion = 1032;  // deflate's largest ratio

// The bytes of one numeric element of a data type, 0 for a type that is not numeric.
std::uint64_t numericSize(std::uint32_t type) {
  switch (type) {
    case miINT8: case miUINT8: return 1;
    case miINT16: case miUINT16: return 2;
    case miINT32: case miUINT32: case miSINGLE: return 4;
    case miDOUBLE: case miINT64: case miUINT64: return 8;
    default: return 0;
  }
}

std::uint64_t padded8(std::uint64_t bytes) { return (bytes + 7) / 8 * 8; }

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

// The file, read where asked. Every read is bounded by the caller against the file's size.
class File {
 public:
  explicit File(const std::string& path) : file_(std::fopen(path.c_str(), "rb")) {
    if (!file_) throw InputError(path + ": cannot open the file for reading");
    if (fseeko(file_.get(), 0, SEEK_END) != 0) throw InputError(path + ": cannot read the file");
    const off_t end = ftello(file_.get());
    if (end < 0) throw InputError(path + ": cannot read the file");
    size_ = static_cast<std::uint64_t>(end);
  }
  std::uint64_t size() const { return size_; }
  // `bytes` bytes at `offset` (within the file: the caller's check).
  std::vector<unsigned char> read(std::uint64_t offset, std::size_t bytes, const std::string& path) const {
    std::vector<unsigned char> out(bytes);
    if (bytes == 0) return out;
    if (fseeko(file_.get(), static_cast<off_t>(offset), SEEK_SET) != 0 ||
        std::fread(out.data(), 1, bytes, file_.get()) != bytes) {
      throw InputError(path + ": cannot read the file");
    }
    return out;
  }

 private:
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::uint64_t size_ = 0;
};

// A data element's tag: type, byte count, where its data start and where the next element starts (all
// offsets in the buffer the tag was read from).
struct Tag {
  std::uint32_t type = 0;
  std::uint64_t bytes = 0;
  std::uint64_t data = 0;  // offset of the data
  std::uint64_t next = 0;  // offset of the next element (padded to 8 bytes)
};

// Checks the header of one miMATRIX element, held (a prefix of it, at least) in `buffer`: `limit` is the
// element's byte count, which the buffer may fall short of (then only what it holds can be checked, and a
// sub-element beyond it is refused: a real header is far shorter than the window).
class MatrixHeader {
 public:
  MatrixHeader(const std::vector<unsigned char>& buffer, std::uint64_t start, std::uint64_t limit, bool swap,
               const std::string& path, std::string where)
      : buffer_(buffer), start_(start), end_(start + limit), swap_(swap), path_(path), where_(std::move(where)) {}

  void check() {
    std::uint64_t at = start_;
    const Tag flags = tag(at, "the array flags");
    if (flags.type != miUINT32 || flags.bytes != 8) {
      fail("its array flags are not 8 bytes of miUINT32 (type " + std::to_string(flags.type) + ", " +
           std::to_string(flags.bytes) + " bytes)");
    }
    const std::uint32_t flag_word = word(flags.data);
    at = flags.next;
    const Tag dims = tag(at, "the dimensions");
    if (dims.type != miINT32 || dims.bytes < 8 || dims.bytes % 4 != 0) {
      fail("its dimensions are not two or more miINT32 (type " + std::to_string(dims.type) + ", " +
           std::to_string(dims.bytes) + " bytes)");
    }
    std::uint64_t elements = 1;
    bool overflow = false;
    std::ostringstream shape;
    for (std::uint64_t d = 0; d < dims.bytes / 4; ++d) {
      const std::uint64_t extent = word(dims.data + 4 * d);
      shape << (d > 0 ? " x " : "") << extent;
      if (extent != 0 && elements > std::numeric_limits<std::uint64_t>::max() / extent) overflow = true;
      elements *= extent;
    }
    at = dims.next;
    const Tag name = tag(at, "the name");
    if (name.type != miINT8) fail("its name is not miINT8 (type " + std::to_string(name.type) + ")");
    name_ = std::string(reinterpret_cast<const char*>(buffer_.data() + name.data), static_cast<std::size_t>(name.bytes));
    name_ = name_.substr(0, name_.find('\0'));
    at = name.next;

    const std::uint32_t class_type = flag_word & 0xFF;
    const std::string label = variable();
    if (class_type != mxDOUBLE_CLASS) {
      // matio's classes are numbered as MAT's (0 to MAT_C_OPAQUE = 17): any other is no enumerator
      const std::string what = class_type <= MAT_C_OPAQUE ? matClassName(static_cast<matio_classes>(class_type))
                                                          : "of class " + std::to_string(class_type) + ", not a double array";
      throw InputError(label + " is " + what + "; expected a real double vector");
    }
    if ((flag_word & kComplexFlag) != 0) throw InputError(label + " is complex; expected a real double vector");
    const Tag real = tag(at, "the real part", false);
    const std::uint64_t size = numericSize(real.type);
    if (size == 0) fail("its real part is of type " + std::to_string(real.type) + ", not a numeric type");
    if (overflow || elements > real.bytes / size) {
      fail("it declares " + shape.str() + " elements, but its real part holds " + std::to_string(real.bytes) +
           " bytes of " + std::to_string(size) + "-byte elements");
    }
  }

  const std::string& name() const { return name_; }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(where_ + (name_.empty() ? "" : " (variable " + inQuotes(name_) + ")") + ": " + what +
                     ": the file is corrupt");
  }
  std::string variable() const { return path_ + ": variable " + inQuotes(name_); }

  std::uint32_t word(std::uint64_t at) const {
    std::uint32_t value;
    std::memcpy(&value, buffer_.data() + at, 4);
    return swap_ ? __builtin_bswap32(value) : value;
  }

  // The tag at `at` (the normal 8-byte one, or the small data element format: the byte count in the upper
  // 16 bits, at most 4 data bytes in the tag's second word), checked to lie within the element and within
  // the buffer, data included.
  Tag tag(std::uint64_t at, const char* what, bool data_in_window = true) const {
    std::ostringstream where;
    where << what << " (at byte " << (at - start_) << " of the variable)";
    if (at + 8 > end_) fail(where.str() + " lies beyond the element's " + std::to_string(end_ - start_) + " bytes");
    if (at + 8 > buffer_.size()) fail(where.str() + " lies beyond the header window that lpvfe checks");
    Tag t;
    const std::uint32_t first = word(at);
    if ((first >> 16) != 0) {
      t.type = first & 0xFFFF;
      t.bytes = first >> 16;
      t.data = at + 4;
      t.next = at + 8;
      if (t.bytes > 4) fail(where.str() + ": a small data element of " + std::to_string(t.bytes) + " bytes (at most 4)");
      return t;
    }
    t.type = first;
    t.bytes = word(at + 4);
    t.data = at + 8;
    if (t.bytes > end_ - t.data) {
      fail(where.str() + " declares " + std::to_string(t.bytes) + " bytes, more than the element's " +
           std::to_string(end_ - t.data) + " left");
    }
    t.next = std::min(end_, t.data + padded8(t.bytes));
    // The data of the sub-elements lpvfe reads here (flags, dimensions, name) must be in the buffer.
    if (data_in_window && t.data + t.bytes > buffer_.size()) {
      fail(where.str() + " declares " + std::to_string(t.bytes) + " bytes, more than the header window that lpvfe checks");
    }
    return t;
  }

  const std::vector<unsigned char>& buffer_;
  std::uint64_t start_, end_;
  bool swap_;
  const std::string& path_;
  std::string where_;
  std::string name_;
};

// The first kMatHeaderWindow bytes (or fewer, if the stream ends) of a compressed element's `bytes`
// bytes at `offset`.
std::vector<unsigned char> inflateStart(const File& file, std::uint64_t offset, std::uint64_t bytes,
                                        const std::string& path, const std::string& where, bool& ended) {
  std::vector<unsigned char> out(kMatHeaderWindow);
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) throw std::runtime_error("zlib: inflateInit failed");
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&stream, inflateEnd);
  stream.next_out = out.data();
  stream.avail_out = static_cast<uInt>(out.size());
  std::uint64_t consumed = 0;
  ended = false;
  std::vector<unsigned char> chunk;
  while (stream.avail_out > 0 && !ended) {
    if (stream.avail_in == 0) {
      if (consumed == bytes) break;  // the element's bytes end before the stream does
      const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(bytes - consumed, 1024));
      chunk = file.read(offset + consumed, take, path);
      consumed += take;
      stream.next_in = chunk.data();
      stream.avail_in = static_cast<uInt>(take);
    }
    const int status = inflate(&stream, Z_NO_FLUSH);
    if (status == Z_STREAM_END) {
      ended = true;
    } else if (status != Z_OK && status != Z_BUF_ERROR) {
      std::ostringstream message;
      message << where << ": its compressed data are not a zlib stream (zlib: "
              << (stream.msg != nullptr ? stream.msg : "error " + std::to_string(status)) << "): the file is corrupt";
      throw InputError(message.str());
    }
  }
  out.resize(out.size() - stream.avail_out);
  return out;
}

}  // namespace

void precheckMatFile(const std::string& path) {
  const File file(path);
  const std::string not_mat = path + ": not a MAT file that matio can read";
  if (file.size() < 128) {
    throw InputError(not_mat + " (" + std::to_string(file.size()) + " bytes, shorter than the 128-byte MAT header)");
  }
  const std::vector<unsigned char> header = file.read(0, 128, path);
  bool swap = false;
  if (header[126] == 'I' && header[127] == 'M') {
    swap = false;
  } else if (header[126] == 'M' && header[127] == 'I') {
    swap = true;
  } else {
    throw InputError(not_mat + " (no MAT v5/v7/v7.3 header: the endian indicator at byte 126 is not IM or MI;"
                               " MAT v4 files are not read)");
  }
  const unsigned low = swap ? header[125] : header[124], high = swap ? header[124] : header[125];
  const unsigned version = high << 8 | low;
  if (version == 0x0200) {  // v7.3: an HDF5 file with the MAT header in its 512-byte user block
    static constexpr unsigned char kHdf5[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1A, '\n'};
    if (file.size() < 520 || std::memcmp(file.read(512, 8, path).data(), kHdf5, 8) != 0) {
      throw InputError(not_mat + " (a MAT v7.3 header without HDF5's signature at byte 512)");
    }
    return;
  }
  if (version != 0x0100) {
    std::ostringstream message;
    message << not_mat << " (version 0x" << std::hex << version << " at byte 124; expected 0x100, v5/v7, or 0x200, v7.3)";
    throw InputError(message.str());
  }

  std::uint64_t offset = 128;
  while (file.size() - offset >= 8) {
    const std::vector<unsigned char> tag_bytes = file.read(offset, 8, path);
    std::uint32_t type, bytes;
    std::memcpy(&type, tag_bytes.data(), 4);
    std::memcpy(&bytes, tag_bytes.data() + 4, 4);
    if (swap) {
      type = __builtin_bswap32(type);
      bytes = __builtin_bswap32(bytes);
    }
    std::ostringstream where_text;
    where_text << path << ": the data element at byte " << offset;
    const std::string where = where_text.str();
    const std::uint64_t left = file.size() - offset - 8;
    if (type != miMATRIX && type != miCOMPRESSED) {
      throw InputError(where + " is of type " + std::to_string(type) +
                       ", not a variable (miMATRIX, 14, or miCOMPRESSED, 15): the file is corrupt");
    }
    if (bytes > left) {
      throw InputError(where + " declares " + std::to_string(bytes) + " bytes, more than the " + std::to_string(left) +
                       " left in the file: the file is corrupt");
    }
    if (bytes == 0) throw InputError(where + " is an empty variable (no array header): the file is corrupt");
    if (type == miMATRIX) {
      const std::vector<unsigned char> window =
          file.read(offset + 8, static_cast<std::size_t>(std::min<std::uint64_t>(bytes, kMatHeaderWindow)), path);
      MatrixHeader(window, 0, bytes, swap, path, where).check();
    } else {
      bool ended = false;
      const std::vector<unsigned char> inflated = inflateStart(file, offset + 8, bytes, path, where, ended);
      if (inflated.size() < 8) {
        throw InputError(where + ": its compressed data inflate to " + std::to_string(inflated.size()) +
                         " bytes, fewer than a variable's tag: the file is corrupt");
      }
      std::uint32_t inner_type, inner_bytes;
      std::memcpy(&inner_type, inflated.data(), 4);
      std::memcpy(&inner_bytes, inflated.data() + 4, 4);
      if (swap) {
        inner_type = __builtin_bswap32(inner_type);
        inner_bytes = __builtin_bswap32(inner_bytes);
      }
      const std::string inner = where + " (compressed)";
      if (inner_type != miMATRIX) {
        throw InputError(inner + " inflates to a data element of type " + std::to_string(inner_type) +
                         ", not a variable (miMATRIX, 14): the file is corrupt");
      }
      if (inner_bytes > kZlibExpansion * bytes) {
        throw InputError(inner + " declares " + std::to_string(inner_bytes) + " inflated bytes, more than " +
                         std::to_string(bytes) + " compressed bytes can hold: the file is corrupt");
      }
      if (ended && inflated.size() - 8 < std::min<std::uint64_t>(inner_bytes, kMatHeaderWindow - 8)) {
        throw InputError(inner + " declares " + std::to_string(inner_bytes) + " bytes, but its compressed data end after " +
                         std::to_string(inflated.size() - 8) + ": the file is corrupt");
      }
      MatrixHeader(inflated, 8, inner_bytes, swap, path, inner).check();
    }
    offset += 8 + bytes;
  }
}

}  // namespace lpvfe::io::detail
