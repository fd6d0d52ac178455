#pragma once
// The run-time LPV fault observer (the paper's eq 26 and Fig 5), discrete and allocation-free.
//
// Per sample k, with the gains file's exact first-order-hold table (io/gains_file.h), k counting the samples
// aligned by the rate estimator (rate_estimator.h: the outputs lag the sensors by its delay()):
//   rho[k]   = F_ER[k]                 online damper model (online_damper_model.h): the model's own force,
//                                      limited only by the damper model's own force_max (if it has one)
//   u[k]     = F_s(z_def[k]) - k_s z_def[k]   the known nonlinear part of the spring (0 for a linear spring),
//                                              which acts exactly where the damper force acts (docs/paper-notes.md 4.5)
//   v[k]     = [z_def[k]; z_s''[k]; u[k]],  r = (rho[k-1] + rho[k]) / 2,  r_s = sat(r, +-rho_max)
//   s        = r / r_s (1 inside the design range, > 1 beyond it),  T_s = diag(I, s, I) (s on alpha)
//   x_hat[k] = T_s^-1 ( Phi(r_s) T_s x_hat[k-1] + Gamma(r_s) v[k-1] + GammaRamp(r_s) (v[k] - v[k-1]) )
//   alpha_hat[k] = x_hat[k](alpha)     the estimate at t[k], using the samples up to k
// Only the gain schedule is clamped to the design range, never the force in the model (docs/estimation.md,
// "The force range"). Beyond rho_max the model's output is alpha * r = (s alpha) * r_s: the plant at force
// r with fault alpha is exactly the plant at r_s with fault s alpha (alpha enters only as the product
// alpha rho). So the observer runs the design's edge observer on the scaled state T_s x_hat and scales back.
// For frozen |r| > rho_max its error dynamics are T_s^-1 (A_cl(r_s)) T_s: the same eigenvalues (decay rate
// beta) as at the edge, and the noise-to-e_alpha norms of the edge divided by s. Clamping the force as well
// (the observer before) made alpha_hat read r / rho_max times too high. What is not covered: a force that
// varies while beyond the range (T_s varies) has no common-P certificate; the samples are counted
// (outside_design_range) and reported.
// Phi, Gamma, GammaRamp are linearly interpolated in rho inside one segment of the schedule (banded:
// rho <= -rho_eps, |rho| < rho_eps where alpha is frozen and held exactly, rho >= rho_eps; paper-vertex:
// one segment). Why not forward Euler: the wheel-hop mode (~234 rad/s) and the observer's fast poles (up to
// max_pole_magnitude) make it inaccurate or unstable at 1 kHz (docs/paper-notes.md 4.6). The hold is exact for frozen
// rho and inputs linear over the sample; rho at the interval's mean makes the scheme second order in T.
// The schedule that runs (ScheduleReport): by default a compact "smooth" schedule derived from the table at
// construction, the same for the library and `lpvfe codegen` (docs/embedded.md, "The compact schedule"):
// per segment of the table each entry of [Phi Gamma GammaRamp] is a constant (if it varies by at most
// kConstantTolerance of its column's scale over the segment) or a polynomial of degree 1 (where that fits
// the table to rounding) or 2 in rho, least squares on the segment's grid points; a segment that is the
// mirror image of another (M(-rho) = S M(rho) diag(S, I), S = -1 on alpha: the banded design's symmetry, to
// kMirrorTolerance) is not stored. It is used only if it matches the table at every grid point to
// smooth_tolerance of each column's scale and its Phi is as stable as the table's (spectral radius of the
// moving modes <= max(e^{-beta T}, the table's) + kRadiusTolerance at every grid point and interval
// midpoint); otherwise the table runs, as before (ScheduleReport::reason says why).
// Initial state: at rest, alpha_hat = 1 (a healthy damper until the data say otherwise).
// The sample time is the gains file's: feeding data at another rate is refused by the callers.
// The per-sample step is the run-time kernel's (src/kernel/lpvfe_kernel.c: lpvfe_lpv_prepare, lpvfe_lpv_finish),
// the one `lpvfe codegen` copies beside the tables: this class builds the kernel's design from the gains file
// (the tables in the kernel's layout, shared by copies of the observer) and converts samples.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/estimation/online_damper_model.h"
#include "lpvfe/io/gains_file.h"

namespace lpvfe::estimation {

struct LpvObserverOptions {
  RateOptions rate;                 // how the damper model gets z_def_dot (rate_estimator.h)
  bool compensate_spring = true;    // feed the known spring nonlinearity as the known force u
  double alpha_initial = 1.0;
  // Alpha is also held while |z_def_dot| < this many standard deviations of the rate's noise (the rate
  // estimator's output for the gains file's z_def noise): there the sign of the rate, and so the Coulomb
  // part of rho (+-beta1 d_c), is a coin toss (docs/paper-notes.md 4.4). Holding alpha at any rho keeps the banded
  // guarantee: P is block-diagonal, so the other error states still decay at rate beta. 0: off.
  double rate_uncertainty_factor = 3.0;
  // s: first-order low-pass on the reported alpha_hat (0: off). The online damper model's errors at each
  // zero crossing of the rate make alpha_hat ripple at twice the road frequency; a stable filter of unit DC
  // gain and |F(jw)| <= 1 in cascade keeps every bound of the design (||F T|| <= ||T|| for both norms), and
  // its pole 1/time_constant (10 1/s) stays faster than the decay rate beta.
  double output_time_constant = 0.1;
  // The bounds alpha is projected onto after every update (alpha_min > alpha_max: off). A damper that sticks
  // and slips (a slow or small road) feeds the few updates it allows a model force of the wrong size, and
  // alpha_hat then wanders (to 2.0 on a 4 Hz, 5.6 mm road, verdict not_excited). The true alpha is in
  // [0, 1]; 1.2 leaves room for the model_mismatch test (alpha_hat persistently above 1 + its threshold).
  // With the banded design's block-diagonal P the clamp is the projection in the Lyapunov metric, so it never
  // increases V(e) and the guarantee stands; for the paper-vertex design (no guarantee) it is only a bound.
  double alpha_min = 0.0;
  double alpha_max = 1.2;
  // The compact schedule (see above) when it fits; false: always the table.
  bool smooth_schedule = true;
  double smooth_tolerance = 1e-6;  // max |compact - table| at the grid points, relative to each column's scale
};

// How the schedule is represented at run time (LpvObserver::schedule()).
struct ScheduleReport {
  bool smooth = false;      // the compact schedule runs; false: the table
  std::string reason;       // why the table runs ("" when smooth)
  int blocks = 0;           // stored segments of coefficients
  int mirrored = 0;         // segments taken from their mirror image
  int constant_entries = 0; // per block, of n x columns
  int varying_entries = 0;  // per block: quadratics (c2 = 0 for a degree-1 segment)
  int max_degree = 0;
  bool shared_constants = false;  // every block has the same constants (stored once)
  double fit_error = 0.0;   // max over grid points and entries of |compact - table| / the column's scale
  double mirror_error = 0.0;  // max |M(-rho) - S M(rho) diag(S, I)| / the column's scale (mirrored pairs)
  double radius_margin = 0.0; // max over the checked rho of radius(compact Phi) - the bound (<= tolerance)
};

class LpvObserver final : public FaultEstimator {
 public:
  static constexpr int kMaxStates = 7;
  static constexpr double kConstantTolerance = 1e-9;  // of the column's scale: an entry stored once per segment
  static constexpr double kMirrorTolerance = 1e-12;   // of the column's scale: a segment from its mirror image
  static constexpr double kRadiusTolerance = 1e-6;    // the compact Phi's spectral radius over the bound
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxStates>;
  using InputMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxStates, 3>;

  // Throws std::invalid_argument if the gains file's table is inconsistent (it is validated on reading).
  explicit LpvObserver(const io::GainsFile& gains, const LpvObserverOptions& options = {});

  std::string name() const override { return "lpv"; }
  void reset() override;
  // prepare(raw) then finish(aligned zs_ddot).
  EstimatorOutput step(const SensorSample& sample) override;

  // The step in two phases, for corners whose chassis acceleration is corrected with the other corners'
  // estimated forces (coupled_corner_observers.h). prepare() runs the rate estimator and the damper model
  // on raw sample k and returns the aligned sample k - delay() the step will use; finish() completes it with
  // that sample's chassis acceleration `zs_ddot` (m/s^2), which the caller may have corrected.
  const SensorSample& prepare(const SensorSample& raw);
  EstimatorOutput finish(double zs_ddot);
  // After prepare(): the suspension force on the body at the aligned sample as this corner estimates it,
  // -F_s(z_def) - alpha_hat rho (N, vehicle/full_vehicle.h's f_i), with the alpha_hat of the last step.
  double estimatedBodyForce() const;

  Vector state() const;  // the observer's state x_hat (alpha unfiltered, before the output low-pass)
  double sampleTime() const { return sample_time_; }
  int delay() const { return delay_; }  // samples the outputs lag the sensors (rate_estimator.h)
  const vehicle::VehicleParameters& vehicle() const { return vehicle_; }
  // The kernel's design: its pointers stay valid while this observer (or a copy of it) lives.
  const lpvfe_lpv_design& kernelDesign() const;
  const ScheduleReport& schedule() const;
  // The matrices the update uses at the interval's rho (clamped to the design range), in the running schedule:
  // Phi (n x n), Gamma and GammaRamp (n x 3; an unused column is 0).
  void scheduleAt(double rho, Matrix& phi, InputMatrix& gamma, InputMatrix& gamma_ramp) const;

  // The tables and segments the design points into: built once, immutable, shared by copies of the observer
  // and by observers built from the same gains and options (a memo in lpv_observer.cpp).
  struct Tables;

 private:
  static void buildSmoothSchedule(Tables& t, const io::GainsFile& gains, double tolerance);

  vehicle::VehicleParameters vehicle_;
  double sample_time_;
  int delay_;
  std::shared_ptr<const Tables> tables_;
  lpvfe_lpv_state state_{};
  SensorSample aligned_;  // of the prepared sample
};

}  // namespace lpvfe::estimation
