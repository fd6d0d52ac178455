// libFuzzer harness: stress campaign files (io/stress_campaign_file.h), beside the shipped one so that its
// relative scenario paths resolve.
#include "fuzz_input.h"
#include "lpvfe/io/stress_campaign_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "scenarios/stress/fuzzed.toml");
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::io::loadStressCampaign(path); });
  return 0;
}
