// libFuzzer harness: scenario files (io/scenario_file.h).
#include "fuzz_input.h"
#include "lpvfe/io/scenario_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "scenarios/fuzzed.toml");
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::io::loadScenario(path); });
  return 0;
}
