// libFuzzer harness: MAT logs (io/time_series.h, through matio).
#include "fuzz_input.h"
#include "lpvfe/io/time_series.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "fuzzed.mat");
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::io::readTimeSeriesMat(path); });
  return 0;
}
