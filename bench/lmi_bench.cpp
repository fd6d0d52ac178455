// Solve time of a typical LMI: the bounded real lemma (min g, P > 0, BRL < 0) of a random stable
// 7-state, 2-input, 2-output system with feedthrough (29 scalar variables, blocks of 7 and 11 rows),
// the size of the augmented fault-estimation model. Setup (building the expressions) and solve are
// timed separately.
#include <benchmark/benchmark.h>

#include <random>

#include "lpvfe/lmi/problem.h"

namespace {

struct System {
  Eigen::MatrixXd A, B, C, D;
};

System randomStableSystem(int n, int m, int p, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto random = [&](int rows, int cols) {
    Eigen::MatrixXd matrix(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) matrix(i, j) = normal(generator);
    return matrix;
  };
  System system{random(n, n), random(n, m), random(p, n), 0.5 * random(p, m)};
  const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(system.A, false).eigenvalues().real().maxCoeff();
  system.A -= (abscissa + 0.2) * Eigen::MatrixXd::Identity(n, n);
  return system;
}

lpvfe::lmi::Problem boundedRealLemma(const System& s) {
  using namespace lpvfe::lmi;
  Problem problem;
  const MatrixVariable P = problem.symmetric(static_cast<int>(s.A.rows()), "P");
  const ScalarVariable g = problem.scalar("g");
  const Eigen::MatrixXd Im = Eigen::MatrixXd::Identity(s.B.cols(), s.B.cols());
  const Eigen::MatrixXd Ip = Eigen::MatrixXd::Identity(s.C.rows(), s.C.rows());
  problem.addPositiveDefinite(P, "P > 0");
  problem.addNegativeDefinite(block({{s.A.transpose() * P + P * s.A, P * s.B, s.C.transpose()},
                                     {transpose(P * s.B), -g * Im, s.D.transpose()},
                                     {s.C, s.D, -g * Ip}}),
                              "bounded real lemma");
  problem.minimize(g);
  return problem;
}

void BM_BoundedRealLemmaSetup(benchmark::State& state) {
  const System system = randomStableSystem(7, 2, 2, 3U);
  for (auto _ : state) {
    lpvfe::lmi::Problem problem = boundedRealLemma(system);
    benchmark::DoNotOptimize(problem);
  }
}
BENCHMARK(BM_BoundedRealLemmaSetup)->Unit(benchmark::kMicrosecond);

void BM_BoundedRealLemmaSolve(benchmark::State& state) {
  const System system = randomStableSystem(7, 2, 2, 3U);
  const lpvfe::lmi::Problem problem = boundedRealLemma(system);
  lpvfe::lmi::SolverOptions options;
  options.equilibrate = state.range(0) != 0;
  int iterations = 0;
  for (auto _ : state) {
    const lpvfe::lmi::SolveSummary summary = problem.solve(options);
    if (!summary.ok()) state.SkipWithError(summary.BriefReport().c_str());
    iterations = summary.iterations;
    benchmark::DoNotOptimize(summary);
  }
  state.counters["csdp_iterations"] = iterations;
}
BENCHMARK(BM_BoundedRealLemmaSolve)->Arg(1)->Arg(0)->ArgName("equilibrate")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
