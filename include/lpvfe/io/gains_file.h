#pragma once
// Observer gains files (TOML): everything the run-time observer needs, and where it came from.
// `lpvfe design` writes one; `lpvfe analyze`, `estimate`, `simulate --gains` and `codegen` read it.
//
// This is pure data on purpose: the run-time side (estimation/, the generated C code) reads it without
// linking the synthesis (lpv/, which links GPL SLICOT). lpv/gains_export.h fills it from a design.
//
// Conventions: SI units; x_a = [z_s, z_s', z_us, z_us', alpha, w_m...]; y = [z_def, z_s'']; rho = F_ER in N.
// Continuous observer: x_a_hat' = A(rho) x_a_hat + L(rho) (y - C(rho) x_a_hat), A = A0 + rho A1, C = C0 + rho C1.
// Discrete observer: exact first-order-hold discretisation of the frozen observer over one sample (the
// inputs v = [y; u] varying linearly between samples, rho frozen at the interval's mean):
//   x_a_hat[k] = Phi(rho) x_a_hat[k-1] + Gamma(rho) v[k-1] + GammaRamp(rho) (v[k] - v[k-1]),
// u a known force (N) entering like the damper force (B2, D2): the known nonlinear part of the spring.
// Why first-order hold: the measured signals are samples of continuous signals; holding them constant
// (zero-order hold) lags the observer by half a sample, an alpha bias of a few 1e-3 on the paper's road.
// with Phi, Gamma tabulated on rho_grid (ascending, covering [-rho_max, rho_max], its points include
// +-rho_eps on both sides of each band edge) and interpolated linearly in rho between grid points of the
// same segment (gains_file.cpp documents the interpolation error bound that the design checked).
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lpvfe/io/design_choices.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::io {

inline constexpr int kGainsFormatVersion = 1;

struct GainsFile {
  std::string source;  // path it was read from, for messages
  std::string digest;  // as read ("" for an old file without one); the writer computes its own
  std::vector<std::string> load_warnings;  // what the reader accepted but the user should know (an edited file, ...)
  // Provenance
  std::string software_version;
  std::string created;           // UTC time stamp
  std::string vehicle_file;      // the vehicle file the design used
  vehicle::VehicleParameters vehicle;
  // The three choices as enums (io/design_choices.h); the file holds their names (toName).
  RoadKind road_model = RoadKind::kSine;
  double road_parameter = 0.0;   // sine: angular frequency rad/s; first-order: corner rad/s
  double noise_z_def = 0.0, noise_zs_ddot = 0.0, noise_road = 0.0, noise_force = 0.0;
  // Design
  Scheduling scheduling = Scheduling::kBanded;
  Objective objective = Objective::kFixedHinf;
  double rho_max = 0.0;          // N
  double rho_eps = 0.0;          // N (banded: alpha frozen for |rho| < rho_eps; paper-vertex: 0)
  double decay_rate = 0.0;       // 1/s
  double max_pole_magnitude = 0.0;  // rad/s
  double theta = 0.0;
  // What the synthesis LMIs weighed (key design.performance_output, written only when not "alpha", so
  // that files of the default design are unchanged): with all-states, trace_n and gamma_inf bound every
  // scaled error state's channel, e_alpha's among them.
  PerformanceOutput performance_output = PerformanceOutput::kAlpha;
  // The pole regions beyond the decay half-plane and the magnitude (keys design.pole_disk_center, 1/s, and
  // design.min_damping_ratio, written only when not 0, like performance_output), so that a design can be
  // solved again from the file alone (`lpvfe analyze --pareto`).
  double pole_disk_center = 0.0;
  double min_damping_ratio = 0.0;
  double trace_n = 0.0;          // ||T_{e_alpha nu}||_2^2 bound
  double gamma_inf = 0.0;        // ||T_{e_alpha dw}||_inf bound, 1/m
  // The delivered gains' own bounds (lpv/certified_bounds.h: each norm certified with its own Lyapunov
  // matrix once L is fixed), ||T_{e_alpha nu}||_2 (a norm, not squared) and ||T_{e_alpha dw}||_inf (1/m).
  // +inf: not certified, or a file from before lpvfe stored them (the keys are optional; "none" in the file).
  double certified_h2 = std::numeric_limits<double>::infinity();
  double certified_hinf = std::numeric_limits<double>::infinity();
  std::string solver_status;
  std::string solver_report;
  std::string guarantee;
  // Independent verification (lpv/verification.h)
  int verification_points = 0;
  int verification_failures_in_scope = 0;
  int verification_failures_out_of_scope = 0;
  double verification_worst_abscissa = 0.0;  // 1/s, in scope
  // Model and gains
  int alpha_index = 4;
  Eigen::MatrixXd A0, A1, C0, C1, B_w, B_nu, D_nu;
  std::vector<double> vertex_rho;
  std::vector<Eigen::MatrixXd> vertex_gain;  // L at the vertices (n x 2)
  // Discrete table
  double sample_time = 0.0;  // s
  std::vector<double> rho_grid;
  std::vector<Eigen::MatrixXd> phi;    // n x n per grid point
  std::vector<Eigen::MatrixXd> gamma;       // n x 3 per grid point: columns z_def, z_s'', known force
  std::vector<Eigen::MatrixXd> gamma_ramp;  // n x 3 per grid point: the same inputs' change over the sample
  double interpolation_error = 0.0;    // max relative error of the interpolated Phi, Gamma at interval midpoints

  int states() const { return static_cast<int>(A0.rows()); }
  // The choices (the same as the members; kept for readability at the call sites).
  RoadKind roadKind() const { return road_model; }
  Scheduling schedulingKind() const { return scheduling; }
  Objective objectiveKind() const { return objective; }
};

struct GainsReadOptions {
  // An edited file (its content no longer matches its digest) is loaded, with a warning, instead of refused.
  bool allow_edited = false;
};

// Writes atomically, with the content digest of io/gains_digest.h (key `digest`). Throws InputError if the
// directory cannot be written.
void writeGainsFile(const GainsFile& gains, const std::string& path);
// Reads and validates, in this order, each failure an InputError naming the file and the key:
//   1. structure: format, version, every field present, consistent dimensions (e.g. a gains file made for
//      another model: a different state count);
//   2. content (io/gains_checks.h): finite entries, sane physical ranges, an ordered grid, a stable discrete
//      observer, matrices consistent with the vehicle section;
//   3. the digest: a file whose content does not match its `digest` was edited after `lpvfe design` wrote it
//      and is refused, unless options.allow_edited (then a load warning). A file without a digest (written
//      before gains files had one) loads with a load warning.
// The warnings are in the result's load_warnings; the commands print them and list them in their JSON.
GainsFile readGainsFile(const std::string& path, const GainsReadOptions& options = {});

// The same in memory, for handing a design to another process (a campaign's MPI ranks): the text
// writeGainsFile writes, and readGainsFile's reading of such a text (`label` names it in messages and
// warnings). Every number is written in its shortest exact form, so a design read back equals the one
// written, bit for bit.
std::string gainsFileText(const GainsFile& gains);
GainsFile parseGainsText(const std::string& text, const std::string& label, const GainsReadOptions& options = {});

}  // namespace lpvfe::io
