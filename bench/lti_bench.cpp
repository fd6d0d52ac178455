// Cost of the SLICOT-backed system norms at the sizes the project uses: 7 states is the observer error
// system of the augmented quarter car (4 plant + alpha + 2 road-model states); 20 states stands for a
// full-vehicle-sized model. Synthesis and verification scans call these once per grid point, so their
// cost bounds how fine a rho grid is affordable.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <random>

#include "lpvfe/lti/frequency_response.h"
#include "lpvfe/lti/norms.h"

namespace {

using lpvfe::lti::StateSpace;

// A reproducible random stable system with spectral abscissa -0.1 (lightly damped modes: a realistic,
// not a flattering, case for the H-infinity iteration).
StateSpace randomStableSystem(int n, int m, int p, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto randomMatrix = [&](int rows, int cols) {
    Eigen::MatrixXd matrix(rows, cols);
    for (int j = 0; j < cols; ++j) {
      for (int i = 0; i < rows; ++i) {
        matrix(i, j) = normal(generator);
      }
    }
    return matrix;
  };
  Eigen::MatrixXd A = randomMatrix(n, n);
  const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().real().maxCoeff();
  A -= (abscissa + 0.1) * Eigen::MatrixXd::Identity(n, n);
  return StateSpace::strictlyProper(A, randomMatrix(n, m), randomMatrix(p, n));
}

void BM_HinfNorm(benchmark::State& state) {
  const StateSpace system = randomStableSystem(static_cast<int>(state.range(0)), 2, 2, 42);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lpvfe::lti::hinfNorm(system));
  }
}
BENCHMARK(BM_HinfNorm)->Arg(7)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_H2Norm(benchmark::State& state) {
  const StateSpace system = randomStableSystem(static_cast<int>(state.range(0)), 2, 2, 42);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lpvfe::lti::h2Norm(system));
  }
}
BENCHMARK(BM_H2Norm)->Arg(7)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_H2NormFromGramian(benchmark::State& state) {
  const StateSpace system = randomStableSystem(static_cast<int>(state.range(0)), 2, 2, 42);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lpvfe::lti::h2NormFromGramian(system));
  }
}
BENCHMARK(BM_H2NormFromGramian)->Arg(7)->Arg(20)->Unit(benchmark::kMicrosecond);

// For comparison: a 1000-point sigma_max sweep, the brute-force alternative to hinfNorm.
void BM_PeakGainOnGrid1000(benchmark::State& state) {
  const StateSpace system = randomStableSystem(static_cast<int>(state.range(0)), 2, 2, 42);
  const std::vector<double> grid = lpvfe::lti::logspace(1e-2, 1e2, 1000);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lpvfe::lti::peakGainOnGrid(system, grid));
  }
}
BENCHMARK(BM_PeakGainOnGrid1000)->Arg(7)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
