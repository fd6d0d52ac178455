// libFuzzer harness: design configurations (io/design_config.h).
#include "fuzz_input.h"
#include "lpvfe/io/design_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "designs/fuzzed.toml");
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::io::loadDesignConfig(path); });
  return 0;
}
