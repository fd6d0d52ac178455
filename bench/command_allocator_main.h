#pragma once
// main() of the benchmarks that time what the lpvfe command runs (plants, campaign cases): the allocator as
// the command sets it (io/batch_allocator.h), so a run's columns reuse the memory the previous run freed
// instead of faulting it in again, as in a campaign or a run of `lpvfe simulate`.
#include <benchmark/benchmark.h>

#include "lpvfe/io/batch_allocator.h"

namespace lpvfe::bench {

inline int runWithTheCommandsAllocator(int argc, char** argv) {
  io::useBatchAllocator();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace lpvfe::bench
