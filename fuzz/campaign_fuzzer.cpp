// libFuzzer harness: campaign files (campaign/campaign_file.h), beside the shipped campaigns so that their
// relative scenario paths resolve.
#include "fuzz_input.h"
#include "lpvfe/campaign/campaign_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "campaigns/fuzzed.toml");
  // At most 10^4 cases: building one takes about 100 us under AddressSanitizer, so the users' bound (10^5)
  // would reach libFuzzer's 10 s timeout on a large but valid file (found on the CI machine, 2026-12-25).
  // The bound's check is the same code; the unit tests read files at the users' bound.
  constexpr std::size_t kHarnessMaxCases = 10000;
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::campaign::loadCampaign(path, kHarnessMaxCases); });
  return 0;
}
