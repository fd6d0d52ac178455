#pragma once
// The C allocator's policy for a batch process (the `lpvfe` command; the benchmarks time the same): freed
// memory stays in the process for the next run instead of going back to the kernel.
//
// Why: a simulation allocates its output columns afresh (a full vehicle's 41 columns of a 10 s drive are
// 3.3 MB), and glibc's defaults hand them back when they are freed (blocks above the mmap threshold are
// unmapped; the heap top is trimmed beyond twice it). The next case or run then faults every page in
// again and clears it: measured in bench/simulation_bench (docs/benchmarks.md), a quarter of the bare full
// vehicle's time was the kernel's page faults and memset, and a campaign case ran 1.3-1.7x faster without
// them. Keeping the memory costs nothing in speed; the resident size stays near its peak, which a batch
// process reaches anyway.
// What is set (glibc only; elsewhere nothing): blocks below 32 MiB come from the heap (a 1-hour 1 kHz
// column is 29 MB), and the heap keeps up to 256 MiB free at its top. Not when the user chose for
// themselves (GLIBC_TUNABLES naming glibc.malloc, or a MALLOC_*_ variable): theirs stand. The library
// never calls it: a program linking it (the Python module's host too) keeps its own allocator settings
// unless it calls this itself.
// No result depends on it: allocation changes no arithmetic.
namespace lpvfe::io {

enum class BatchAllocator {
  kApplied,       // the thresholds above are set
  kUserSettings,  // the environment sets the allocator: left alone
  kUnsupported,   // not glibc, or mallopt refused (a sanitizer's allocator)
};

BatchAllocator useBatchAllocator();

}  // namespace lpvfe::io
