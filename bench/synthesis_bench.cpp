// Offline synthesis costs (issue: observer synthesis): one banded design (two CSDP solves: the reachable
// gamma_inf level, then the design), a 20-point Pareto sweep, and the 1001-point verification scan.
#include <benchmark/benchmark.h>

#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/lpv/verification.h"

namespace {

const lpvfe::lpv::AugmentedModel& model() {
  static const lpvfe::lpv::AugmentedModel m =
      lpvfe::lpv::buildAugmentedModel(lpvfe::vehicle::CornerParameters{}, lpvfe::lpv::sineRoadModel(2 * M_PI * 6.9));
  return m;
}

void BM_BandedDesign(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lpvfe::lpv::synthesizeObserver(model(), 21.0, {}));
}

void BM_ParetoSweep20(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lpvfe::lpv::paretoSweep(model(), 21.0, {}, 20));
}

void BM_VerificationScan1001(benchmark::State& state) {
  const lpvfe::lpv::ObserverDesign design = lpvfe::lpv::synthesizeObserver(model(), 21.0, {});
  for (auto _ : state) benchmark::DoNotOptimize(lpvfe::lpv::verifyDesign(design, 1001));
}

BENCHMARK(BM_BandedDesign)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParetoSweep20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VerificationScan1001)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
