// The certified bounds of the delivered gains (certified_bounds.h) checked without the solver: they cover
// SLICOT's frozen norms on a dense grid, they are tight where the theory says they must be (the paper
// vertex's frozen points; H2 with one common P), and the H-inf bound holds along a simulated error
// trajectory whose rho switches fast inside the band (the time-varying claim).
#include "lpvfe/lpv/certified_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "lpvfe/lpv/verification.h"
#include "lpvfe/lti/norms.h"
#include "lpvfe/lti/state_space.h"

namespace lpvfe::lpv {
namespace {

constexpr double kSobenForceMax = 21.0;

AugmentedModel sobenModel() { return buildAugmentedModel(vehicle::CornerParameters{}, sineRoadModel(2 * M_PI * 6.9)); }

// ||e_alpha||_2 / ||dw||_2 of the error system from e(0) = 0 under dw = sin(omega t) (1 mm), with rho
// switching between rho_eps and rho_max every half period of a 20 Hz square wave. RK4, rho fixed per step.
double simulatedGain(const ObserverDesign& design, double omega) {
  const double dt = 1e-4, duration = 4.0;
  const double lo = design.settings.rho_eps, hi = design.settings.rho_max;
  const FrozenErrorSystem at_lo = frozenErrorSystem(design, lo), at_hi = frozenErrorSystem(design, hi);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(design.model.states());
  double out_energy = 0.0, in_energy = 0.0;
  for (int step = 0; step * dt < duration; ++step) {
    const double t = step * dt;
    const FrozenErrorSystem& s = std::fmod(t * 20.0, 1.0) < 0.5 ? at_lo : at_hi;
    const auto f = [&](double time, const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return s.A * x + s.B_w.col(0) * (1e-3 * std::sin(omega * time));
    };
    const Eigen::VectorXd k1 = f(t, e), k2 = f(t + dt / 2, e + dt / 2 * k1), k3 = f(t + dt / 2, e + dt / 2 * k2),
                          k4 = f(t + dt, e + dt * k3);
    e += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double w = 1e-3 * std::sin(omega * (t + dt));
    out_energy += dt * std::pow(design.model.E.dot(e), 2);
    in_energy += dt * w * w;
  }
  return std::sqrt(out_energy / in_energy);
}

TEST(CertifiedBounds, BandedBoundsCoverTheFrozenNormsAndAreFarTighterThanTheSynthesis) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.failure;
  ASSERT_TRUE(design.certified.ok()) << design.certified.hinf_summary.BriefReport();
  EXPECT_DOUBLE_EQ(design.h2Bound(), design.certified.h2);
  EXPECT_DOUBLE_EQ(design.hinfBound(), design.certified.hinf);
  const VerificationReport report = verifyDesign(design, 201);  // checks against the certified bounds
  EXPECT_EQ(report.failures_in_scope, 0);
  EXPECT_LE(report.worst_h2_in_scope, design.certified.h2 * (1.0 + 1e-6));
  EXPECT_LE(report.worst_hinf_in_scope, design.certified.hinf * (1.0 + 1e-6));
  // H2: one common P costs nothing for this model (docs/synthesis.md), so the bound is the worst frozen norm.
  EXPECT_LE(design.certified.h2, 1.01 * report.worst_h2_in_scope);
  // H-inf: a real bound, not the level the synthesis paid for in its shared P.
  EXPECT_LT(design.certified.hinf, 1e-3 * design.gamma_inf);
  // The time-varying claim, along one fast-switching trajectory at the frozen peak frequency.
  const FrozenErrorSystem edge = frozenErrorSystem(design, design.settings.rho_max);
  const double omega = lti::hinfNorm(lti::StateSpace::strictlyProper(edge.A, edge.B_w, edge.E)).peak_frequency;
  EXPECT_LE(simulatedGain(design, std::max(omega, 1.0)), design.certified.hinf);
}

// The paper's design claims its bounds at the two vertices only, frozen, so each vertex has its own P and
// the certified bounds are the frozen norms there (SLICOT), to the solver's accuracy.
TEST(CertifiedBounds, PaperVertexBoundsAreTheVertexNorms) {
  SynthesisSettings settings;
  settings.scheduling = Scheduling::kPaperVertex;
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  ASSERT_TRUE(design.ok()) << design.failure;
  ASSERT_TRUE(design.certified.ok()) << design.certified.hinf_summary.BriefReport();
  double h2 = 0.0, hinf = 0.0;
  for (double rho : design.vertex_rho) {
    const FrozenErrorSystem s = frozenErrorSystem(design, rho);
    h2 = std::max(h2, lti::h2Norm(lti::StateSpace::strictlyProper(s.A, s.B_nu, s.E)));
    hinf = std::max(hinf, lti::hinfNorm(lti::StateSpace::strictlyProper(s.A, s.B_w, s.E)).norm);
  }
  EXPECT_GE(design.certified.h2, h2 * (1.0 - 1e-9));
  EXPECT_LE(design.certified.h2, h2 * (1.0 + 1e-3));
  EXPECT_GE(design.certified.hinf, hinf * (1.0 - 1e-9));
  EXPECT_LE(design.certified.hinf, hinf * (1.0 + 1e-3));
}

// Build 4 of issue 15: the damping sector and a shifted pole disk from the settings hold at every frozen rho
// of the scope, checked on the eigenvalues (Eigen), and the sector binds: without it the design has
// eigenvalues less damped than asked.
TEST(CertifiedBounds, PoleRegionsHoldOnTheEigenvalues) {
  const auto worstDamping = [](const ObserverDesign& d) {
    double worst = 1.0;
    for (int i = 0; i <= 20; ++i) {
      const double rho = d.settings.rho_eps + (d.settings.rho_max - d.settings.rho_eps) * i / 20.0;
      const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(frozenErrorSystem(d, rho).A).eigenvalues();
      for (const std::complex<double>& l : lambda) worst = std::min(worst, -l.real() / std::abs(l));
    }
    return worst;
  };
  SynthesisSettings settings;
  settings.gamma_inf = 100.0;  // a fixed level: one solve (and the two certifications)
  const ObserverDesign plain = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  ASSERT_TRUE(plain.ok()) << plain.failure;
  const double zeta = 0.6;
  ASSERT_LT(worstDamping(plain), zeta) << "the sector would not bind";
  settings.min_damping_ratio = zeta;
  settings.pole_disk_center = 300.0;  // |lambda + 300| <= 1500
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  ASSERT_TRUE(design.ok()) << design.failure;
  EXPECT_GE(worstDamping(design), zeta - 1e-6);
  for (int i = 0; i <= 20; ++i) {
    const double rho = design.settings.rho_eps + (design.settings.rho_max - design.settings.rho_eps) * i / 20.0;
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(frozenErrorSystem(design, rho).A).eigenvalues();
    for (const std::complex<double>& l : lambda) {
      EXPECT_LE(std::abs(l + 300.0), 1500.0 * (1.0 + 1e-6)) << rho;
      EXPECT_LE(l.real(), -design.settings.decay_rate + 1e-6) << rho;
    }
  }
  EXPECT_EQ(verifyDesign(design, 101).failures_in_scope, 0);  // the verification checks the regions too
}

}  // namespace
}  // namespace lpvfe::lpv
