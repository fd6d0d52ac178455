// libFuzzer harness: gains files (io/gains_file.h), read as `--allow-edited-gains` does (a fuzzed file
// never matches its digest, and the checks behind the digest are what is under test), and a file that is
// accepted must give an observer that steps without a crash and with a finite or held estimate.
#include <cmath>

#include "fuzz_input.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/gains_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lpvfe::fuzz::writeInput(data, size, "designs/fuzzed-gains.toml");
  lpvfe::fuzz::expectReadOrInputError([&] {
    const lpvfe::io::GainsFile gains = lpvfe::io::readGainsFile(path, lpvfe::io::GainsReadOptions{.allow_edited = true});
    lpvfe::estimation::LpvObserver observer(gains);
    for (int k = 0; k < 200; ++k) {  // a 5 Hz, 5 mm deflection at d_c = 0.3: the damper excited
      const double t = 1e-3 * k;
      lpvfe::estimation::SensorSample sample;
      sample.z_def = 0.005 * std::sin(2 * M_PI * 5.0 * t);
      sample.zs_ddot = -2.0 * std::sin(2 * M_PI * 5.0 * t);
      sample.d_c = 0.3;
      const double alpha_hat = observer.step(sample).alpha_hat;
      if (!std::isfinite(alpha_hat)) {
        std::fprintf(stderr, "fuzz: an accepted gains file gives alpha_hat = %g at sample %d\n", alpha_hat, k);
        std::abort();
      }
    }
  });
  return 0;
}
