#pragma once
// The interface every fault estimator shares (the LPV observer and the baselines): one call per sensor
// sample, allocation-free, returning the estimate of the loss-of-effectiveness factor alpha.
//
// Inputs per sample (SI): z_def (m) and z_s'' (m/s^2) as measured, the duty cycle d_c applied over the
// sample (fraction in [0, 1]), and optionally a measured deflection rate (NaN when absent: the estimator
// then estimates it from z_def with its RateEstimator, rate_estimator.h). Outputs: the default centred rate
// estimate delays every estimator by a few samples (6 at 1 kHz): the output of step(sample k) is the
// estimate for sample k - delay.
#include <cmath>
#include <limits>
#include <string>

namespace lpvfe::estimation {

struct SensorSample {
  double z_def = 0.0;    // m
  double zs_ddot = 0.0;  // m/s^2
  double d_c = 0.0;      // duty fraction
  double z_def_dot = std::numeric_limits<double>::quiet_NaN();  // m/s, measured (optional)
};

struct EstimatorOutput {
  double alpha_hat = 1.0;
  double rho = 0.0;             // N: the healthy damper force the online model computes (the scheduling variable)
  double z_def_dot = 0.0;       // m/s: the rate the damper model used
  bool alpha_updating = false;  // false while the estimate is held (|rho| too small to tell)
  // true while |rho| (the interval's mean) is beyond the design's scheduling range rho_max: the gain is the
  // range edge's, outside the design's guarantee for a varying rho (LPV observer; always false for the
  // baselines, which have no design range)
  bool outside_design_range = false;
};

class FaultEstimator {
 public:
  virtual ~FaultEstimator() = default;
  virtual std::string name() const = 0;  // "lpv", "smo", "ekf", "lti": the suffix of alpha_hat_<name>
  // Back to the initial state (alpha_hat = 1, at rest): the next step() is as after construction.
  virtual void reset() = 0;
  virtual EstimatorOutput step(const SensorSample& sample) = 0;
};

}  // namespace lpvfe::estimation
