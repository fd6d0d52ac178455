// Simulated seconds per wall-clock second of the plant models (RK4, 4 substeps per 1 ms sample), with
// road, PWM, fault and sensors: what `lpvfe simulate` spends its time on. Reported as the counter
// "sim_s_per_s". Output writing is not included.
#include <benchmark/benchmark.h>

#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"

namespace {

lpvfe::sim::Scenario benchScenario(lpvfe::sim::PlantModel plant) {
  lpvfe::io::setDataDirectory(LPVFE_SOURCE_DIR);
  lpvfe::sim::Scenario s;
  s.duration = 10.0;
  s.dt = 0.001;
  s.plant = plant;
  s.vehicle = lpvfe::io::resolveVehicle(plant == lpvfe::sim::PlantModel::kFullVehicle ? "soben-car-full" : "soben-car", "");
  s.road.amplitude = 0.005;
  s.road.frequency = 6.0;
  s.road.speed = 14.9;
  s.pwm.constant = 0.3;
  return s;
}

void simulate(benchmark::State& state, lpvfe::sim::PlantModel plant) {
  const lpvfe::sim::Scenario scenario = benchScenario(plant);
  for (auto _ : state) benchmark::DoNotOptimize(lpvfe::sim::simulatePlant(scenario));
  state.counters["sim_s_per_s"] =
      benchmark::Counter(scenario.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_QuarterCarNonlinear(benchmark::State& state) { simulate(state, lpvfe::sim::PlantModel::kQuarterCarNonlinear); }
void BM_FullVehicle(benchmark::State& state) { simulate(state, lpvfe::sim::PlantModel::kFullVehicle); }

BENCHMARK(BM_QuarterCarNonlinear)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullVehicle)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
