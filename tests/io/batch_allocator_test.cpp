// The batch allocator policy (io/batch_allocator.h): the user's own allocator settings are left alone, and
// once applied, memory freed by one run is reused by the next without the kernel faulting it in again
// (the property the policy is for, counted with the kernel's own minor-fault counter).
#include "lpvfe/io/batch_allocator.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace lpvfe::io {
namespace {

long minorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Allocates `blocks` blocks of `bytes`, writes every page, frees them; returns the minor faults it took.
// The volatile sum keeps the compiler from removing the allocations.
long faultsOfOneRun(std::size_t blocks, std::size_t bytes) {
  volatile unsigned char sink = 0;
  const long before = minorFaults();
  std::vector<unsigned char*> memory;
  for (std::size_t b = 0; b < blocks; ++b) {
    auto* p = static_cast<unsigned char*>(std::malloc(bytes));
    if (p == nullptr) std::abort();  // 16 MiB in all: a machine without it cannot run the suite anyway
    std::memset(p, static_cast<int>(b + 1), bytes);
    memory.push_back(p);
  }
  for (unsigned char* p : memory) {
    sink = static_cast<unsigned char>(sink + p[bytes / 2]);
    std::free(p);
  }
  return minorFaults() - before;
}

// Sets (or, with nullptr, removes) an environment variable for a scope.
struct ScopedEnvironment {
  ScopedEnvironment(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) saved_ = old;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~ScopedEnvironment() {
    if (saved_) setenv(name_, saved_->c_str(), 1);
    else unsetenv(name_);
  }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;
  const char* name_;
  std::optional<std::string> saved_;
};

TEST(BatchAllocator, LeavesTheUsersOwnAllocatorSettingsAlone) {
  // Whatever the machine's environment sets, the test sets its own.
  const ScopedEnvironment no_trim("MALLOC_TRIM_THRESHOLD_", nullptr), no_mmap("MALLOC_MMAP_THRESHOLD_", nullptr),
      no_pad("MALLOC_TOP_PAD_", nullptr), no_max("MALLOC_MMAP_MAX_", nullptr);
  {
    const ScopedEnvironment user("MALLOC_TRIM_THRESHOLD_", "1000000");
    EXPECT_EQ(useBatchAllocator(), BatchAllocator::kUserSettings);
  }
  {
    const ScopedEnvironment user("GLIBC_TUNABLES", "glibc.pthread.rseq=1:glibc.malloc.mmap_threshold=200000");
    EXPECT_EQ(useBatchAllocator(), BatchAllocator::kUserSettings);
  }
  const ScopedEnvironment other("GLIBC_TUNABLES", "glibc.pthread.rseq=1");  // not the allocator's: applied
  EXPECT_NE(useBatchAllocator(), BatchAllocator::kUserSettings);
}

TEST(BatchAllocator, AFreedRunsMemoryIsReusedWithoutPageFaults) {
  // 8 blocks of 2 MiB (above glibc's default 128 KiB mmap threshold: by default each is unmapped when
  // freed and faulted in again, 512 pages a block: measured here, 4,096 of 4,096 pages on the second run),
  // as a full vehicle's columns of a long drive.
  if (useBatchAllocator() != BatchAllocator::kApplied) {
    GTEST_SKIP() << "the policy is not applied here: not glibc's allocator (a sanitizer's), or the environment sets it";
  }
  constexpr std::size_t kBlocks = 8, kBytes = 2u << 20;
  const long pages = static_cast<long>(kBlocks * kBytes / 4096);
  faultsOfOneRun(kBlocks, kBytes);  // the first run faults its pages in
  const long again = faultsOfOneRun(kBlocks, kBytes);
  EXPECT_LT(again, pages / 20) << "the second run faulted " << again << " of its " << pages << " pages in again";
}

}  // namespace
}  // namespace lpvfe::io
