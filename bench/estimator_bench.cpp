// Run-time cost of the LPV observer: nanoseconds per step (rate estimate, damper model, table lookup and
// interpolation, the update), the four coupled corners of a full vehicle per step of the car, and beside
// them the practical limits: a tight fixed-size loop doing the update's arithmetic alone (two 7x7 and two
// 7x3 interpolations, one 7x7 and two 7x3 matrix-vector products), and the whole step, verdict included, as
// a fixed-size loop for the default design (bare_whole_step.h) against the library's LpvObserver +
// FaultVerdict on the same samples, checked to give the same alpha_hat.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "lpvfe/estimation/coupled_corner_observers.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "bare_whole_step.h"
#include "bench_design.h"
#include "lpvfe/estimation/fault_verdict.h"

namespace {

const lpvfe::io::GainsFile& gains() { return lpvfe::bench::defaultBenchGains(); }

void BM_LpvObserverStep(benchmark::State& state) {
  lpvfe::estimation::LpvObserver observer(gains());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.001;
    const lpvfe::estimation::SensorSample sample{0.005 * std::sin(37.7 * t), 2.0 * std::cos(37.7 * t), 0.3};
    benchmark::DoNotOptimize(observer.step(sample));
  }
  state.counters["corner_steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// What a run pays once before its first step: the observer built from the gains. The first build of a gains
// file and options fits the compact schedule and checks it against the table (FirstBuild: a new tolerance
// each time, so every build misses the memo); every later observer of the same gains and options, as each
// campaign case, coupled corner and `estimate` corner makes, shares that build (Construction).
void BM_LpvObserverFirstBuild(benchmark::State& state) {
  lpvfe::estimation::LpvObserverOptions options;
  for (auto _ : state) {
    options.smooth_tolerance = std::nextafter(options.smooth_tolerance, 1.0);
    benchmark::DoNotOptimize(lpvfe::estimation::LpvObserver(gains(), options));
  }
}

void BM_LpvObserverConstruction(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lpvfe::estimation::LpvObserver(gains()));
}

void BM_CoupledFullVehicleStep(benchmark::State& state) {
  lpvfe::estimation::CoupledCornerObservers observers(gains(), lpvfe::vehicle::FullVehicleParameters{});
  std::array<lpvfe::estimation::SensorSample, 4> samples{};
  double t = 0.0;
  for (auto _ : state) {
    t += 0.001;
    for (std::size_t c = 0; c < 4; ++c) {
      samples[c] = {0.005 * std::sin(37.7 * t + static_cast<double>(c)), 2.0 * std::cos(37.7 * t + static_cast<double>(c)), 0.3};
    }
    benchmark::DoNotOptimize(observers.step(samples));
  }
  state.counters["corner_steps_per_s"] =
      benchmark::Counter(4.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_FixedSizeArithmeticLimit(benchmark::State& state) {
  using M7 = Eigen::Matrix<double, 7, 7>;
  using M73 = Eigen::Matrix<double, 7, 3>;
  const M7 phi0 = M7::Random() * 0.1, phi1 = M7::Random() * 0.1;
  const M73 g0 = M73::Random(), g1 = M73::Random(), r0 = M73::Random(), r1 = M73::Random();
  Eigen::Matrix<double, 7, 1> x = Eigen::Matrix<double, 7, 1>::Random();
  Eigen::Vector3d v = Eigen::Vector3d::Random(), dv = Eigen::Vector3d::Random();
  double w = 0.3;
  for (auto _ : state) {
    w = w > 0.9 ? 0.1 : w + 1e-3;
    const M7 phi = (1 - w) * phi0 + w * phi1;
    const M73 g = (1 - w) * g0 + w * g1, r = (1 - w) * r0 + w * r1;
    x = phi * x + g * v + r * dv;
    benchmark::DoNotOptimize(x);
  }
}

// The samples both whole-step benchmarks see: a 6 Hz deflection and its acceleration, the duty stepping.
struct WholeStepSamples {
  double t = 0.0;
  lpvfe::estimation::SensorSample next() {
    t += 0.001;
    return {0.005 * std::sin(37.7 * t), 2.0 * std::cos(37.7 * t), std::fmod(t, 2.0) < 1.0 ? 0.3 : 0.1};
  }
};

void BM_LibraryWholeStep(benchmark::State& state) {
  lpvfe::estimation::LpvObserver observer(gains());
  lpvfe::estimation::FaultVerdict verdict({}, gains().sample_time);
  WholeStepSamples samples;
  for (auto _ : state) {
    const lpvfe::estimation::EstimatorOutput out = observer.step(samples.next());
    benchmark::DoNotOptimize(verdict.step(out.alpha_hat, out.alpha_updating));
  }
}

using DefaultBareStep = lpvfe::bench::BareWholeStep<7, 13, 11>;  // states, rate window, columns of [x; v; dv]

void BM_BareWholeStep(benchmark::State& state) {
  lpvfe::estimation::LpvObserver observer(gains());
  lpvfe::estimation::FaultVerdict verdict({}, gains().sample_time);
  // Same arithmetic: 20 s of samples through both give the same alpha_hat and verdict, else no figure.
  {
    DefaultBareStep check(observer.kernelDesign(), verdict.kernelDesign());
    WholeStepSamples samples;
    for (int k = 0; k < 20000; ++k) {
      const lpvfe::estimation::SensorSample sample = samples.next();
      const lpvfe::estimation::EstimatorOutput out = observer.step(sample);
      const int library_verdict = static_cast<int>(verdict.step(out.alpha_hat, out.alpha_updating).verdict);
      const double bare = check.step(sample.z_def, sample.zs_ddot, sample.d_c);
      if (bare != out.alpha_hat || check.verdict() != library_verdict) {
        state.SkipWithError("the bare loop and the library disagree: not the same arithmetic");
        return;
      }
    }
  }
  DefaultBareStep bare(observer.kernelDesign(), verdict.kernelDesign());
  WholeStepSamples samples;
  for (auto _ : state) {
    const lpvfe::estimation::SensorSample sample = samples.next();
    benchmark::DoNotOptimize(bare.step(sample.z_def, sample.zs_ddot, sample.d_c));
  }
}

BENCHMARK(BM_LpvObserverStep);
BENCHMARK(BM_LpvObserverFirstBuild)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LpvObserverConstruction)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LibraryWholeStep);
BENCHMARK(BM_BareWholeStep);
BENCHMARK(BM_CoupledFullVehicleStep);
BENCHMARK(BM_FixedSizeArithmeticLimit);

}  // namespace

BENCHMARK_MAIN();
