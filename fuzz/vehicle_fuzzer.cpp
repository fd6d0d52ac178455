// libFuzzer harness: vehicle files, the quarter car and the full vehicle (io/vehicle_file.h).
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "vehicles/fuzzed.toml");
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::io::loadVehicle(path); });
  lpvfe::fuzz::expectReadOrInputError([&] { (void)lpvfe::io::loadFullVehicle(path); });
  return 0;
}
