// libFuzzer harness: CSV logs (io/time_series.h), also the format of alpha and duty-cycle files.
#include "fuzz_input.h"
#include "lpvfe/io/time_series.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "fuzzed.csv");
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::io::readTimeSeriesCsv(path); });
  return 0;
}
