#include "lpvfe/lpv/gains_export.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>
#include "lpvfe/version.h"

namespace lpvfe::lpv {
namespace {

struct Discrete {
  Eigen::MatrixXd phi, gamma, gamma_ramp;
};

Discrete discretizeWithGain(const ObserverDesign& design, double rho, const Eigen::MatrixXd& L, double Ts) {
  const AugmentedModel& m = design.model;
  const Eigen::MatrixXd M = m.A(rho) - L * m.C(rho);
  const Eigen::Index n = M.rows();
  // Inputs: y (2 columns) and a known force u (N) acting where the damper force acts (B2 in the dynamics,
  // D2 in the outputs): the known part of a nonlinear spring (docs/paper-notes.md 4.5).
  Eigen::MatrixXd B(n, L.cols() + 1);
  B << L, m.A1.col(m.alpha_index) - L * m.C1.col(m.alpha_index);
  const Eigen::Index r = B.cols();
  // First-order hold: v(t) = v0 + (t/T) dv; with the state z = [x; v; dv], z' = [[M, B, 0], [0, 0, I/T], [0, 0, 0]] z,
  // so expm of that times T holds [Phi, Gamma, GammaRamp] in its first block row.
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + 2 * r, n + 2 * r);
  big.topLeftCorner(n, n) = M * Ts;
  big.block(0, n, n, r) = B * Ts;
  big.block(n, n + r, r, r) = Eigen::MatrixXd::Identity(r, r);
  const Eigen::MatrixXd e = big.exp();
  Discrete out{e.topLeftCorner(n, n), e.block(0, n, n, r), e.block(0, n + r, n, r)};
  if (design.alphaFrozen(rho) || (M.row(m.alpha_index).norm() == 0.0 && B.row(m.alpha_index).norm() == 0.0)) {
    // alpha' = 0 exactly: write the exact identity row instead of the exponential's rounding of it.
    out.phi.row(m.alpha_index).setZero();
    out.phi(m.alpha_index, m.alpha_index) = 1.0;
    out.gamma.row(m.alpha_index).setZero();
    out.gamma_ramp.row(m.alpha_index).setZero();
  }
  return out;
}

// Segments of the schedule on which the frozen observer is affine in rho. Adjacent segments share their
// edge point (a repeated grid value marks a segment boundary for the run-time lookup); at +-rho_eps the
// band's table holds the frozen observer's value there, used only as the interpolation end point.
std::vector<std::pair<double, double>> segments(const ObserverDesign& design) {
  const SynthesisSettings& s = design.settings;
  if (s.scheduling == Scheduling::kPaperVertex) return {{-s.rho_max, s.rho_max}};
  return {{-s.rho_max, -s.rho_eps}, {-s.rho_eps, s.rho_eps}, {s.rho_eps, s.rho_max}};
}

// The segment's observer at rho. Banded: the segment's constant gain (taken at its middle), so the band's
// edge points use the frozen gain and the outer segments' edge points the active one. Paper vertex: eq (49).
Discrete discretizeIn(const ObserverDesign& design, double rho, double segment_middle, double Ts) {
  const bool banded = design.settings.scheduling == Scheduling::kBanded;
  return discretizeWithGain(design, rho, design.gain(banded ? segment_middle : rho), Ts);
}

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace

io::GainsFile toGainsFile(const ObserverDesign& design, const VerificationReport& verification,
                          const vehicle::VehicleParameters& vehicle, const GainsExportOptions& options) {
  if (design.vertex_gain.empty()) throw std::invalid_argument("toGainsFile: the design has no gains (its solve failed)");
  const AugmentedModel& m = design.model;
  io::GainsFile g;
  g.software_version = kVersion;
  g.created = utcNow();
  g.vehicle_file = options.vehicle_file;
  g.vehicle = vehicle;
  g.road_model = m.road.kind;
  g.road_parameter = m.road.kind == io::RoadKind::kSine ? std::sqrt(-m.road.A_mw(1, 0)) : -m.road.A_mw(0, 0);
  g.noise_z_def = m.noise.z_def;
  g.noise_zs_ddot = m.noise.zs_ddot;
  g.noise_road = m.noise.road_height;
  g.noise_force = m.noise.damper_force;
  const SynthesisSettings& s = design.settings;
  g.scheduling = s.scheduling;
  g.objective = s.objective;
  g.rho_max = s.rho_max;
  g.rho_eps = s.scheduling == Scheduling::kBanded ? s.rho_eps : 0.0;
  g.decay_rate = s.decay_rate;
  g.max_pole_magnitude = s.max_pole_magnitude;
  g.theta = s.objective == Objective::kWeightedSum ? s.theta : 0.0;
  g.performance_output = s.performance_output;
  g.pole_disk_center = s.pole_disk_center;
  g.min_damping_ratio = s.min_damping_ratio;
  g.trace_n = design.trace_n;
  g.gamma_inf = design.gamma_inf;
  g.certified_h2 = design.certified.h2;
  g.certified_hinf = design.certified.hinf;
  g.solver_status = lmi::toString(design.summary.status);
  g.solver_report = design.summary.BriefReport();
  g.guarantee = design.guarantee();
  g.verification_points = static_cast<int>(verification.points.size());
  g.verification_failures_in_scope = verification.failures_in_scope;
  g.verification_failures_out_of_scope = verification.failures_out_of_scope;
  g.verification_worst_abscissa = verification.worst_abscissa_in_scope;
  g.alpha_index = m.alpha_index;
  g.A0 = m.A0;
  g.A1 = m.A1;
  g.C0 = m.C0;
  g.C1 = m.C1;
  g.B_w = m.B_w;
  g.B_nu = m.B_nu;
  g.D_nu = m.D_nu;
  g.vertex_rho = design.vertex_rho;
  g.vertex_gain = design.vertex_gain;
  g.sample_time = options.sample_time;

  for (int points = 2;; points = 2 * points - 1) {
    g.rho_grid.clear();
    g.phi.clear();
    g.gamma.clear();
    g.gamma_ramp.clear();
    double worst = 0.0;
    for (const auto& [low, high] : segments(design)) {
      Discrete previous{};
      for (int i = 0; i < points; ++i) {
        // End points exactly (a shared edge must repeat bit for bit: it marks the segment boundary).
        const double rho = i == points - 1 ? high : low + (high - low) * i / (points - 1);
        const Discrete here = discretizeIn(design, rho, 0.5 * (low + high), options.sample_time);
        if (i > 0) {
          const double mid = 0.5 * (rho + g.rho_grid.back());
          const Discrete exact = discretizeIn(design, mid, 0.5 * (low + high), options.sample_time);
          auto relative = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& exact_value) {
            return (0.5 * (a + b) - exact_value).cwiseAbs().maxCoeff() / exact_value.cwiseAbs().maxCoeff();
          };
          worst = std::max({worst, relative(previous.phi, here.phi, exact.phi), relative(previous.gamma, here.gamma, exact.gamma),
                            relative(previous.gamma_ramp, here.gamma_ramp, exact.gamma_ramp)});
        }
        g.rho_grid.push_back(rho);
        g.phi.push_back(here.phi);
        g.gamma.push_back(here.gamma);
        g.gamma_ramp.push_back(here.gamma_ramp);
        previous = here;
      }
    }
    g.interpolation_error = worst;
    if (worst <= options.interpolation_tolerance || points >= 129) break;
  }
  return g;
}

}  // namespace lpvfe::lpv

namespace lpvfe::lpv {

ObserverDesign designFromGainsFile(const io::GainsFile& g) {
  ObserverDesign design;
  AugmentedModel& m = design.model;
  m.A0 = g.A0;
  m.A1 = g.A1;
  m.C0 = g.C0;
  m.C1 = g.C1;
  m.B_w = g.B_w;
  m.D_w = Eigen::MatrixXd::Zero(g.C0.rows(), 1);
  m.B_nu = g.B_nu;
  m.D_nu = g.D_nu;
  m.alpha_index = g.alpha_index;
  m.E = Eigen::RowVectorXd::Zero(g.states());
  m.E(g.alpha_index) = 1.0;
  m.T = Eigen::MatrixXd::Identity(g.states(), g.states());
  m.T(g.alpha_index, g.alpha_index) = -1.0;
  m.corner = g.vehicle.corner;
  m.road = g.roadKind() == io::RoadKind::kSine ? sineRoadModel(g.road_parameter) : firstOrderRoadModel(g.road_parameter);
  m.noise = NoiseWeights{g.noise_z_def, g.noise_zs_ddot, g.noise_road, g.noise_force};
  SynthesisSettings& s = design.settings;
  s.scheduling = g.schedulingKind();
  s.objective = g.objectiveKind();
  s.rho_max = g.rho_max;
  s.rho_eps = s.scheduling == Scheduling::kBanded ? g.rho_eps : 0.0;
  s.decay_rate = g.decay_rate;
  s.max_pole_magnitude = g.max_pole_magnitude;
  s.theta = g.theta;
  s.gamma_inf = g.gamma_inf;
  s.performance_output = g.performance_output;
  s.pole_disk_center = g.pole_disk_center;
  s.min_damping_ratio = g.min_damping_ratio;
  design.vertex_rho = g.vertex_rho;
  design.vertex_gain = g.vertex_gain;
  design.trace_n = g.trace_n;
  design.gamma_inf = g.gamma_inf;
  // The delivered gains' own bounds, so that analyze checks the frozen norms against what the design
  // reported as its guarantee (h2Bound(), hinfBound()), not the looser synthesis bounds.
  design.certified.h2 = g.certified_h2;
  design.certified.hinf = g.certified_hinf;
  return design;
}

}  // namespace lpvfe::lpv
