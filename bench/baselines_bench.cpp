// Cost of one step() of each baseline fault estimator (smo, ekf, lti) at 1 kHz on the Soben-car, fed a
// recorded-like sine excitation: the number to compare with the sample period (1e6 ns at 1 kHz) and with
// the LPV observer's step. Every step runs the online damper model and its derivative filter too.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "lpvfe/estimation/baselines.h"
#include "lpvfe/io/vehicle_file.h"

namespace {

std::vector<lpvfe::estimation::SensorSample> excitation() {
  std::vector<lpvfe::estimation::SensorSample> samples(4096);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = static_cast<double>(k) * 1e-3, w = 2.0 * std::numbers::pi * 5.0;
    samples[k].z_def = 0.003 * std::sin(w * t);
    samples[k].zs_ddot = -0.5 * w * w * 0.003 * std::sin(w * t + 0.3);
    samples[k].d_c = 0.3;
  }
  return samples;
}

void stepBaseline(benchmark::State& state, const std::string& name) {
  lpvfe::io::setDataDirectory(LPVFE_SOURCE_DIR);
  const auto vehicle = lpvfe::io::loadVehicle(lpvfe::io::resolveVehicle("soben-car", ""));
  const auto estimator = lpvfe::estimation::makeBaseline(name, vehicle, 1e-3, 2.0 * std::numbers::pi * 5.0);
  const auto samples = excitation();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator->step(samples[k]));
    k = (k + 1) % samples.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void constructBaseline(benchmark::State& state, const std::string& name) {
  lpvfe::io::setDataDirectory(LPVFE_SOURCE_DIR);
  const auto vehicle = lpvfe::io::loadVehicle(lpvfe::io::resolveVehicle("soben-car", ""));
  for (auto _ : state) {
    benchmark::DoNotOptimize(lpvfe::estimation::makeBaseline(name, vehicle, 1e-3, 2.0 * std::numbers::pi * 5.0));
  }
}

BENCHMARK_CAPTURE(stepBaseline, smo, std::string("smo"));
BENCHMARK_CAPTURE(stepBaseline, ekf, std::string("ekf"));
BENCHMARK_CAPTURE(stepBaseline, lti, std::string("lti"));
BENCHMARK_CAPTURE(constructBaseline, smo, std::string("smo"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(constructBaseline, ekf, std::string("ekf"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(constructBaseline, lti, std::string("lti"))->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
