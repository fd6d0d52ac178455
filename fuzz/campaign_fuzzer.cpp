// libFuzzer harness: campaign files (campaign/campaign_file.h), beside the shipped campaigns so that their
// relative scenario paths resolve.
#include "fuzz_input.h"
#include "lpvfe/campaign/campaign_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "campaigns/fuzzed.toml");
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::campaign::loadCampaign(path); });
  return 0;
}
