// Simulated seconds per CPU second (per core) of the plant models (what `lpvfe simulate` spends its time on;
// output writing not included), of the estimators on their output, and of the two together: the campaign
// pipeline's halves and the speed targets (docs/benchmarks.md, "Simulation" and "Pipeline"):
//   QuarterCarNonlinear      the bare plant: nonlinear quarter car, 6 Hz sine road, duty 0.3, RK4, 1 step per
//                            1 ms with the sign switches located (time_integration.h)
//   QuarterCarLpv            the bare estimator on the plant's stored output: the LPV observer with its alarm
//                            and verdict (sim::runEstimators), as a campaign case runs it
//   QuarterCarPlantLpv       both, as one case runs them                      target >= 5,000x real time
//   FullVehicle              the bare plant: full vehicle, the same road on all four tracks (wheelbase delay)
//   FullVehicleCoupledLpv    the bare estimator: the four LPV corners with the coupling correction
//   FullVehiclePlantCoupledLpv  both                                          target >= 1,000x real time
// Counter "sim_s_per_cpu_s". 10 s drives; the design (the benchmarks' default, bench_design.h) is made once,
// outside the timing. The estimator benchmarks copy the plant's input columns each iteration (about 1 % of
// their time), since runEstimators appends its outputs to the series.
#include <benchmark/benchmark.h>

#include "bench_design.h"
#include "command_allocator_main.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/plant_simulation.h"

namespace {

using namespace lpvfe;

sim::Scenario drive(sim::PlantModel plant) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario s;
  s.duration = 10.0;
  s.dt = 0.001;
  s.plant = plant;
  s.vehicle = io::resolveVehicle(plant == sim::PlantModel::kFullVehicle ? "soben-car-full" : "soben-car", "");
  s.road.amplitude = 0.005;
  s.road.frequency = 6.0;
  s.road.speed = 14.9;
  s.pwm.constant = 0.3;
  s.fault.kind = vehicle::FaultSpec::Kind::kStep;
  s.fault.t_start = 5.0;
  s.fault.alpha_end = 0.8;
  return s;
}

// The columns the estimators read: a small copy per iteration.
io::TimeSeries inputsOnly(const io::TimeSeries& run) {
  io::TimeSeries in;
  for (const std::string& name : run.names) {
    if (name == "t" || name.starts_with("z_def") || name.starts_with("zs_ddot") || name.starts_with("d_c")) in.add(name, run.column(name));
  }
  return in;
}

void count(benchmark::State& state, const sim::Scenario& s) {
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(s.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void runLpv(io::TimeSeries& run) {
  auto estimators = estimation::makeEstimators({"lpv"}, bench::defaultBenchGains());
  sim::runEstimators(run, estimators, estimation::VerdictOptions{}, 0.001);
}

void runCoupled(io::TimeSeries& run, const vehicle::FullVehicleParameters& body) {
  sim::runCoupledLpv(run, bench::defaultBenchGains(), body, estimation::VerdictOptions{}, 0.001);
}

void BM_QuarterCarNonlinear(benchmark::State& state) {
  const sim::Scenario s = drive(sim::PlantModel::kQuarterCarNonlinear);
  for (auto _ : state) benchmark::DoNotOptimize(sim::simulatePlant(s));
  count(state, s);
}

void BM_QuarterCarLpv(benchmark::State& state) {
  const sim::Scenario s = drive(sim::PlantModel::kQuarterCarNonlinear);
  const io::TimeSeries in = inputsOnly(sim::simulatePlant(s));
  for (auto _ : state) {
    io::TimeSeries run = in;
    runLpv(run);
    benchmark::DoNotOptimize(run);
  }
  count(state, s);
}

void BM_QuarterCarPlantLpv(benchmark::State& state) {
  const sim::Scenario s = drive(sim::PlantModel::kQuarterCarNonlinear);
  for (auto _ : state) {
    io::TimeSeries run = sim::simulatePlant(s);
    runLpv(run);
    benchmark::DoNotOptimize(run);
  }
  count(state, s);
}

void BM_FullVehicle(benchmark::State& state) {
  const sim::Scenario s = drive(sim::PlantModel::kFullVehicle);
  for (auto _ : state) benchmark::DoNotOptimize(sim::simulatePlant(s));
  count(state, s);
}

void BM_FullVehicleCoupledLpv(benchmark::State& state) {
  const sim::Scenario s = drive(sim::PlantModel::kFullVehicle);
  const vehicle::FullVehicleParameters body = io::loadFullVehicle(s.vehicle);
  const io::TimeSeries in = inputsOnly(sim::simulatePlant(s));
  for (auto _ : state) {
    io::TimeSeries run = in;
    runCoupled(run, body);
    benchmark::DoNotOptimize(run);
  }
  count(state, s);
}

void BM_FullVehiclePlantCoupledLpv(benchmark::State& state) {
  const sim::Scenario s = drive(sim::PlantModel::kFullVehicle);
  const vehicle::FullVehicleParameters body = io::loadFullVehicle(s.vehicle);
  for (auto _ : state) {
    io::TimeSeries run = sim::simulatePlant(s);
    runCoupled(run, body);
    benchmark::DoNotOptimize(run);
  }
  count(state, s);
}

BENCHMARK(BM_QuarterCarNonlinear)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuarterCarLpv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuarterCarPlantLpv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullVehicle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullVehicleCoupledLpv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullVehiclePlantCoupledLpv)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return lpvfe::bench::runWithTheCommandsAllocator(argc, argv); }
