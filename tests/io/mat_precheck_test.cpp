// The MAT pre-validation (src/io/mat_precheck.h, docs/fuzzing.md "MAT pre-validation"): a file whose
// structure declares more than it holds is refused with an InputError naming the file, the data element's
// byte offset and, once read, the variable, before matio parses (and allocates for) it; the files matio
// writes (v5 uncompressed and compressed, v7.3) still pass (mat_reader_test.cpp, time_series_test.cpp). And
// a file that made matio 1.5.23 take gigabytes in its own header parsing is refused at once, in a child
// process whose address space is limited.
#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <matio.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io_test_support.h"
#include "lpvfe/io/time_series.h"

#if defined(__SANITIZE_ADDRESS__)
#define LPVFE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LPVFE_TEST_ASAN 1
#endif
#endif

namespace lpvfe::io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::inputErrorMessage;
using testing::readText;
using testing::TemporaryDirectory;
using testing::writeText;

// One variable t = [0, 1, 2]' written by matio: uncompressed, its element at byte 128 is laid out as
//   128 miMATRIX tag | 136 array flags tag, 144 flags | 152 dims tag, 160 dims | 168 name (small element)
//   | 176 real part tag, 184 data
std::string matioFile(const std::string& path, matio_compression compression) {
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  EXPECT_NE(file, nullptr);
  double data[3] = {0.0, 1.0, 2.0};
  std::size_t dims[2] = {3, 1};
  matvar_t* variable = Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data, MAT_F_DONT_COPY_DATA);
  EXPECT_EQ(Mat_VarWrite(file, variable, compression), 0);
  Mat_VarFree(variable);
  Mat_Close(file);
  return readText(path);
}

void put32(std::string& bytes, std::size_t at, std::uint32_t value) { std::memcpy(bytes.data() + at, &value, 4); }

std::string readError(const std::string& path) {
  return inputErrorMessage([&] { (void)readTimeSeriesMat(path); });
}

TEST(MatPrecheck, TheFilesMatioWritesPass) {
  TemporaryDirectory directory;
  for (const matio_compression compression : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    const std::string path = directory.file("t.mat");
    matioFile(path, compression);
    EXPECT_EQ(readTimeSeriesMat(path).column("t"), (std::vector<double>{0.0, 1.0, 2.0}));
  }
}

// A big-endian v5 file ("MI"), as MATLAB wrote on big-endian machines: every tag read byte-swapped.
TEST(MatPrecheck, ABigEndianFileIsCheckedAndRead) {
  TemporaryDirectory directory;
  std::string bytes = std::string("MATLAB 5.0 MAT-file, big-endian").append(116 - 31, ' ') + std::string(8, '\0');
  bytes += std::string("\x01\x00MI", 4);
  const auto be32 = [&](std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) bytes += static_cast<char>((v >> shift) & 0xFF);
  };
  be32(14), be32(72);              // miMATRIX, 72 bytes
  be32(6), be32(8), be32(6), be32(0);  // array flags: mxDOUBLE_CLASS
  be32(5), be32(8), be32(3), be32(1);  // dimensions 3 x 1
  be32(0x00010001), bytes += std::string("t\0\0\0", 4);  // the name, a small element
  be32(9), be32(24);               // miDOUBLE, 24 bytes
  for (const double value : {0.0, 1.0, 2.0}) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, 8);
    be32(static_cast<std::uint32_t>(bits >> 32)), be32(static_cast<std::uint32_t>(bits));
  }
  const std::string path = writeText(directory.file("be.mat"), bytes);
  EXPECT_EQ(readTimeSeriesMat(path).column("t"), (std::vector<double>{0.0, 1.0, 2.0}));
  bytes[128 + 4] = 0x7F;  // the element's byte count, big-endian: 0x7F000048
  writeText(path, bytes);
  EXPECT_THAT(readError(path), StartsWith(path + ": the data element at byte 128 declares 2130706504 bytes"));
}

TEST(MatPrecheck, AHeaderThatIsNotV5OrV73IsRefused) {
  TemporaryDirectory directory;
  const std::string path = directory.file("x.mat");
  std::string bytes = matioFile(path, MAT_COMPRESSION_NONE);
  writeText(path, bytes.substr(0, 100));
  EXPECT_EQ(readError(path), path + ": not a MAT file that matio can read (100 bytes, shorter than the 128-byte MAT header)");
  std::string v4 = bytes;
  v4[126] = 'X';
  writeText(path, v4);
  EXPECT_THAT(readError(path), StartsWith(path + ": not a MAT file that matio can read (no MAT v5/v7/v7.3 header"));
  std::string version = bytes;
  version[124] = 0x07;
  writeText(path, version);
  EXPECT_THAT(readError(path), StartsWith(path + ": not a MAT file that matio can read (version 0x107 at byte 124"));
  std::string hdf5 = bytes;
  hdf5[125] = 0x02;
  hdf5[124] = 0x00;
  writeText(path, hdf5);
  EXPECT_EQ(readError(path), path + ": not a MAT file that matio can read (a MAT v7.3 header without HDF5's signature at byte 512)");
}

TEST(MatPrecheck, AnUncompressedElementThatDeclaresMoreThanItHoldsIsRefused) {
  TemporaryDirectory directory;
  const std::string path = directory.file("x.mat");
  const std::string bytes = matioFile(path, MAT_COMPRESSION_NONE);
  ASSERT_EQ(bytes.size(), 208u);

  std::string element = bytes;
  put32(element, 132, 0xFFFFFFF0u);
  writeText(path, element);
  EXPECT_EQ(readError(path), path + ": the data element at byte 128 declares 4294967280 bytes, more than the 72 left in "
                                    "the file: the file is corrupt");
  std::string type = bytes;
  put32(type, 128, 3);
  writeText(path, type);
  EXPECT_EQ(readError(path), path + ": the data element at byte 128 is of type 3, not a variable (miMATRIX, 14, or "
                                    "miCOMPRESSED, 15): the file is corrupt");
  std::string dims = bytes;
  put32(dims, 160, 0x7FFFFFFFu);
  writeText(path, dims);
  EXPECT_EQ(readError(path), path + ": the data element at byte 128 (variable 't'): it declares 2147483647 x 1 elements, "
                                    "but its real part holds 24 bytes of 8-byte elements: the file is corrupt");
  std::string name = bytes;
  put32(name, 168, 1);           // the name as a normal element, of
  put32(name, 172, 0x7FFFFFF0u);  // 2 GB
  writeText(path, name);
  EXPECT_EQ(readError(path), path + ": the data element at byte 128: the name (at byte 32 of the variable) declares "
                                    "2147483632 bytes, more than the element's 32 left: the file is corrupt");
  std::string real = bytes;
  put32(real, 176, 14);
  writeText(path, real);
  EXPECT_EQ(readError(path), path + ": the data element at byte 128 (variable 't'): its real part is of type 14, not a "
                                    "numeric type: the file is corrupt");
  std::string cell = bytes;
  cell[144] = 1;  // mxCELL_CLASS: matio would read every cell's header
  writeText(path, cell);
  EXPECT_EQ(readError(path), path + ": variable 't' is a cell array; expected a real double vector");
  cell[144] = static_cast<char>(200);  // no class of MAT's (nor an enumerator of matio's: the fuzzer's UBSan finding)
  writeText(path, cell);
  EXPECT_EQ(readError(path), path + ": variable 't' is of class 200, not a double array; expected a real double vector");
}

TEST(MatPrecheck, ACompressedElementIsCheckedOnItsInflatedHeader) {
  TemporaryDirectory directory;
  const std::string path = directory.file("x.mat");
  const std::string bytes = matioFile(path, MAT_COMPRESSION_ZLIB);
  std::uint32_t type = 0, compressed = 0;
  std::memcpy(&type, bytes.data() + 128, 4);
  std::memcpy(&compressed, bytes.data() + 132, 4);
  ASSERT_EQ(type, 15u);
  ASSERT_EQ(bytes.size(), 136u + compressed);
  // the inflated element (the uncompressed file's, from byte 128), edited, compressed again
  std::string inner = matioFile(directory.file("plain.mat"), MAT_COMPRESSION_NONE).substr(128);
  const auto recompressed = [&](const std::string& edited) {
    uLongf size = compressBound(static_cast<uLong>(edited.size()));
    std::string out(size, '\0');
    EXPECT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(edited.data()),
                       static_cast<uLong>(edited.size())),
              Z_OK);
    out.resize(size);
    std::string file = bytes.substr(0, 136) + out;
    put32(file, 132, static_cast<std::uint32_t>(out.size()));
    return writeText(path, file);
  };
  recompressed(inner);
  EXPECT_EQ(readTimeSeriesMat(path).column("t"), (std::vector<double>{0.0, 1.0, 2.0}));

  std::string dims = inner;
  put32(dims, 32, 0x7FFFFFFFu);
  recompressed(dims);
  EXPECT_EQ(readError(path), path + ": the data element at byte 128 (compressed) (variable 't'): it declares 2147483647 x 1 "
                                    "elements, but its real part holds 24 bytes of 8-byte elements: the file is corrupt");
  std::string declared = inner;
  put32(declared, 4, 0xFFFFFFF0u);
  recompressed(declared);
  EXPECT_THAT(readError(path), HasSubstr("declares 4294967280 inflated bytes, more than"));

  std::string garbage = bytes;
  garbage[136] = 0x00;  // not a zlib header
  writeText(path, garbage);
  EXPECT_THAT(readError(path), StartsWith(path + ": the data element at byte 128: its compressed data are not a zlib stream"));
}

// fuzz/regressions/mat/matio-dims-4gb.mat: 1,794 bytes (the mat harness found it again in 13 s, 2026-12-24,
// beside the first such finding, 932 bytes, not kept) whose dimensions sub-element declares 4294967295 bytes:
// matio 1.5.23 allocates for and reads that many dimensions in Mat_VarReadNextInfo (a libFuzzer timeout). Read in a child whose address space is limited to 512 MB more than it
// has (not under AddressSanitizer, whose shadow memory needs terabytes of it): exit 2, an InputError, fast.
TEST(MatPrecheck, AFileThatMadeMatioTakeGigabytesIsRefusedAtOnceInLittleMemory) {
  const std::string path = std::string(LPVFE_SOURCE_DIR) + "/fuzz/regressions/mat/matio-dims-4gb.mat";
  ASSERT_EQ(std::filesystem::file_size(path), 1794u);
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const auto start = std::chrono::steady_clock::now();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
#ifndef LPVFE_TEST_ASAN
    std::string status = readText("/proc/self/status");
    const std::size_t at = status.find("VmSize:");
    const unsigned long long kb = at == std::string::npos ? 0 : std::stoull(status.substr(at + 7));
    const rlim_t limit = static_cast<rlim_t>((kb + 512 * 1024) * 1024);
    const struct rlimit rl{limit, limit};
    if (::setrlimit(RLIMIT_AS, &rl) != 0) ::_exit(3);
#endif
    int code = 0;
    std::string message;
    try {
      (void)readTimeSeriesMat(path);
    } catch (const InputError& e) {
      code = 2;
      message = e.what();
    } catch (...) {
      code = 1;
    }
    (void)!::write(pipe_fds[1], message.data(), message.size());
    ::_exit(code);
  }
  ::close(pipe_fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(WIFEXITED(status)) << "the child died (signal " << WTERMSIG(status) << ")";
  EXPECT_EQ(WEXITSTATUS(status), 2) << "expected an InputError";
  EXPECT_EQ(message, path + ": the data element at byte 128: the dimensions (at byte 16 of the variable) declares "
                            "4294967295 bytes, more than the element's 352 left: the file is corrupt");
  EXPECT_LT(seconds, 2.0);
}

}  // namespace
}  // namespace lpvfe::io
