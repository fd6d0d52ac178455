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

// ||e_alpha||_2 / ||dw||_2 of e' = A(t) e + B(t) dw from e(0) = 0 under dw = 1 mm sin(omega t), over
// `duration` s, RK4 with dt = 1e-4 s; `system(t)` returns the frozen error system in force at t.
template <typename SystemAt>
double simulatedL2Gain(const ObserverDesign& design, double omega, double duration, SystemAt system) {
  const double dt = 1e-4;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(design.model.states());
  double out_energy = 0.0, in_energy = 0.0;
  const auto f = [&](double time, const Eigen::VectorXd& x) -> Eigen::VectorXd {
    const FrozenErrorSystem s = system(time);
    return s.A * x + s.B_w.col(0) * (1e-3 * std::sin(omega * time));
  };
  for (int step = 0; step * dt < duration; ++step) {
    const double t = step * dt;
    const Eigen::VectorXd k1 = f(t, e), k2 = f(t + dt / 2, e + dt / 2 * k1), k3 = f(t + dt / 2, e + dt / 2 * k2),
                          k4 = f(t + dt, e + dt * k3);
    e += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double w = 1e-3 * std::sin(omega * (t + dt));
    out_energy += dt * std::pow(design.model.E.dot(e), 2);
    in_energy += dt * w * w;
  }
  return std::sqrt(out_energy / in_energy);
}

// The simulated gain with rho switching between rho_eps and rho_max every half period of a 20 Hz square
// wave (rho held over each RK4 step: the switch falls on a step boundary).
double simulatedGain(const ObserverDesign& design, double omega) {
  const FrozenErrorSystem at_lo = frozenErrorSystem(design, design.settings.rho_eps);
  const FrozenErrorSystem at_hi = frozenErrorSystem(design, design.settings.rho_max);
  return simulatedL2Gain(design, omega, 4.0, [&](double t) {
    const double step_start = std::floor(t / 1e-4 + 1e-9) * 1e-4;
    return std::fmod(step_start * 20.0, 1.0) < 0.5 ? at_lo : at_hi;
  });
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

// --- the rate-bounded H-inf bound (P(rho) = P0 + theta P1, certifyRateBoundedHinf) --------------------

// ||e_alpha||_2 / ||dw||_2 of the error system from e(0) = 0 under dw = 1 mm sin(omega t), with rho a
// triangle wave between rho_eps and rho_max whose slope is +-rate (N/s): the fastest trajectory the
// rate-bounded bound covers. A_cl and B are affine in rho inside the band (L is constant there), so they are
// interpolated between the band's ends. RK4 with rho evaluated at each stage's time.
double simulatedGainAtRate(const ObserverDesign& design, double omega, double rate) {
  const double lo = design.settings.rho_eps, hi = design.settings.rho_max, period = 2.0 * (hi - lo) / rate;
  const FrozenErrorSystem at_lo = frozenErrorSystem(design, lo), at_hi = frozenErrorSystem(design, hi);
  return simulatedL2Gain(design, omega, 3.0, [&](double t) {
    const double phase = std::fmod(t, period) / period;  // 0..1: up, then down
    const double theta = phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase;
    FrozenErrorSystem s = at_lo;
    s.A = (1.0 - theta) * at_lo.A + theta * at_hi.A;
    s.B_w = (1.0 - theta) * at_lo.B_w + theta * at_hi.B_w;
    return s;
  });
}

// Issue 15's target for the default design: an H-inf bound within 3x of the worst frozen norm, with the
// rate of rho bounded by what the damper's lag allows (2 force_max / tau = 2100 N/s for the Soben car). The
// common P (rho jumping anywhere at any rate) certifies 50x. Checked without the solver: the bound covers
// SLICOT's frozen norms on the check grid and on the verification's own grid, and a simulated error
// trajectory with rho sweeping the band at the bound's rate has a smaller L2 gain.
TEST(RateBoundedHinf, TheDefaultDesignIsWithinThreeTimesItsWorstFrozenNormAtTheDampersRate) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.failure;
  const double rate = damperForceRateBound(vehicle::DamperParameters{});
  EXPECT_DOUBLE_EQ(rate, 2.0 * 21.0 / 0.020);
  const RateBoundedHinf bound = certifyRateBoundedHinf(design, rate);
  ASSERT_TRUE(bound.ok()) << bound.summary.BriefReport();
  std::printf("[rate-bounded] %.0f N/s: bound %.4g 1/m = %.3f x the worst frozen %.4g (common P: %.1f x)\n", rate,
              bound.hinf, bound.ratio(), bound.worst_frozen_hinf, design.certified.hinf / bound.worst_frozen_hinf);
  EXPECT_GE(bound.hinf, bound.worst_frozen_hinf * (1.0 - 1e-9));
  EXPECT_LE(bound.ratio(), 3.0);
  EXPECT_LT(bound.hinf, 0.2 * design.certified.hinf);
  const VerificationReport report = verifyDesign(design, 201);
  EXPECT_LE(report.worst_hinf_in_scope, bound.hinf * (1.0 + 1e-6));
  const FrozenErrorSystem edge = frozenErrorSystem(design, design.settings.rho_max);
  const double omega = lti::hinfNorm(lti::StateSpace::strictlyProper(edge.A, edge.B_w, edge.E)).peak_frequency;
  for (const double w : {std::max(omega, 1.0), 2 * M_PI * 6.9}) {
    EXPECT_LE(simulatedGainAtRate(design, w, rate), bound.hinf) << "omega " << w;
  }
}

// A slower rho can only help and a faster one only cost: the bound grows with the rate bound, from near the
// worst frozen norm at rate 0 towards the common-P bound (rate unbounded). And the full-size corner (its
// own damper's rate, 2 x 4000 N / 0.015 s) meets the 3x target too.
TEST(RateBoundedHinf, GrowsWithTheRateAndHoldsOnAFullSizeCorner) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.failure;
  double previous = 0.0;
  for (const double rate : {0.0, 2100.0, 21000.0}) {
    const RateBoundedHinf bound = certifyRateBoundedHinf(design, rate);
    ASSERT_TRUE(bound.ok()) << rate << ": " << bound.summary.BriefReport();
    EXPECT_GE(bound.hinf, previous * (1.0 - 1e-3)) << rate;
    EXPECT_LE(bound.hinf, design.certified.hinf * (1.0 + 1e-3)) << rate;
    if (rate == 0.0) {
      EXPECT_LE(bound.ratio(), 1.3);
    }
    std::printf("[rate-bounded] %g N/s: %.3f x the worst frozen\n", rate, bound.ratio());
    previous = bound.hinf;
  }
  vehicle::CornerParameters corner;
  corner.m_s = 300.0;
  corner.m_us = 40.0;
  corner.k_s = 2.0e4;
  corner.k_t = 2.0e5;
  vehicle::DamperParameters damper;
  damper.k_nom = 0.0;
  damper.c_nom = 1500.0;
  damper.tau = 0.015;
  damper.beta1 = 1500.0;
  damper.force_max = 4000.0;
  const ObserverDesign full = synthesizeObserver(buildAugmentedModel(corner, sineRoadModel(2 * M_PI * 1.5)), 4000.0,
                                                 SynthesisSettings{});
  ASSERT_TRUE(full.ok()) << full.failure;
  const RateBoundedHinf bound = certifyRateBoundedHinf(full, damperForceRateBound(damper));
  ASSERT_TRUE(bound.ok()) << bound.summary.BriefReport();
  std::printf("[rate-bounded] full-size corner, %.0f N/s: %.3f x the worst frozen (common P: %.1f x)\n", bound.rate_bound,
              bound.ratio(), full.certified.hinf / bound.worst_frozen_hinf);
  EXPECT_LE(bound.ratio(), 3.0);
  EXPECT_GE(bound.hinf, bound.worst_frozen_hinf * (1.0 - 1e-9));
}

TEST(RateBoundedHinf, RefusesWhatItCannotCertify) {
  SynthesisSettings settings;
  settings.scheduling = Scheduling::kPaperVertex;
  const ObserverDesign vertex = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  ASSERT_TRUE(vertex.ok()) << vertex.failure;
  EXPECT_THROW(certifyRateBoundedHinf(vertex, 100.0), std::invalid_argument);
  const ObserverDesign banded = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(banded.ok()) << banded.failure;
  EXPECT_THROW(certifyRateBoundedHinf(banded, -1.0), std::invalid_argument);
  EXPECT_THROW(certifyRateBoundedHinf(banded, std::nan("")), std::invalid_argument);
  EXPECT_THROW(certifyRateBoundedHinf(banded, 100.0, {}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::lpv
