#include "lpvfe/io/batch_allocator.h"

#include <cstdlib>
#include <cstring>
#include <initializer_list>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace lpvfe::io {

BatchAllocator useBatchAllocator() {
#if defined(__GLIBC__)
  if (const char* tunables = std::getenv("GLIBC_TUNABLES"); tunables && std::strstr(tunables, "glibc.malloc.")) {
    return BatchAllocator::kUserSettings;
  }
  for (const char* name : {"MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TOP_PAD_", "MALLOC_MMAP_MAX_"}) {
    if (std::getenv(name)) return BatchAllocator::kUserSettings;
  }
  constexpr int kMmapThreshold = 32 << 20;   // bytes: glibc's dynamic threshold stops at 32 MiB as well
  constexpr int kTrimThreshold = 256 << 20;  // bytes
  // mallopt returns 1 on success; setting either turns glibc's dynamic thresholds off, so both are set.
  if (mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1 && mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1) {
    return BatchAllocator::kApplied;
  }
#endif
  return BatchAllocator::kUnsupported;
}

}  // namespace lpvfe::io
