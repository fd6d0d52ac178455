#include "lpvfe/lpv/gains_export.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include "lpvfe/lti/discretize.h"
#include "lpvfe/lti/state_space.h"
#include "lpvfe/version.h"

namespace lpvfe::lpv {
namespace {

struct Discrete {
  Eigen::MatrixXd phi, gamma;
};

Discrete discretize(const ObserverDesign& design, double rho, double Ts) {
  const Eigen::MatrixXd L = design.gain(rho);
  const Eigen::MatrixXd M = design.model.A(rho) - L * design.model.C(rho);
  const int n = static_cast<int>(M.rows());
  const lti::DiscreteStateSpace d = lti::zeroOrderHold(
      lti::StateSpace(M, L, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Zero(n, L.cols())), Ts);
  return {d.A, d.B};
}

// Segments of the schedule on which the frozen observer is affine in rho. The frozen band's edges belong to
// the outer segments (alpha is frozen for |rho| < rho_eps strictly), so the band segment is sampled on a
// closed interval just inside them: the run-time lookup interpolates the frozen table only strictly inside.
std::vector<std::pair<double, double>> segments(const ObserverDesign& design) {
  const SynthesisSettings& s = design.settings;
  if (s.scheduling == Scheduling::kPaperVertex) return {{-s.rho_max, s.rho_max}};
  const double inside = s.rho_eps * (1.0 - 1e-12);
  return {{-s.rho_max, -s.rho_eps}, {-inside, inside}, {s.rho_eps, s.rho_max}};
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
  g.road_model = m.road.name;
  g.road_parameter = m.road.name == "sine" ? std::sqrt(-m.road.A_mw(1, 0)) : -m.road.A_mw(0, 0);
  g.noise_z_def = m.noise.z_def;
  g.noise_zs_ddot = m.noise.zs_ddot;
  g.noise_road = m.noise.road_height;
  const SynthesisSettings& s = design.settings;
  g.scheduling = toString(s.scheduling);
  g.objective = toString(s.objective);
  g.rho_max = s.rho_max;
  g.rho_eps = s.scheduling == Scheduling::kBanded ? s.rho_eps : 0.0;
  g.decay_rate = s.decay_rate;
  g.max_pole_magnitude = s.max_pole_magnitude;
  g.theta = s.objective == Objective::kWeightedSum ? s.theta : 0.0;
  g.trace_n = design.trace_n;
  g.gamma_inf = design.gamma_inf;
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
    double worst = 0.0;
    for (const auto& [low, high] : segments(design)) {
      Discrete previous{};
      for (int i = 0; i < points; ++i) {
        const double rho = low + (high - low) * i / (points - 1);
        const Discrete here = discretize(design, rho, options.sample_time);
        if (i > 0) {
          const double mid = 0.5 * (rho + g.rho_grid.back());
          const Discrete exact = discretize(design, mid, options.sample_time);
          worst = std::max({worst,
                            (0.5 * (previous.phi + here.phi) - exact.phi).cwiseAbs().maxCoeff() / exact.phi.cwiseAbs().maxCoeff(),
                            (0.5 * (previous.gamma + here.gamma) - exact.gamma).cwiseAbs().maxCoeff() /
                                exact.gamma.cwiseAbs().maxCoeff()});
        }
        g.rho_grid.push_back(rho);
        g.phi.push_back(here.phi);
        g.gamma.push_back(here.gamma);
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
  m.road = g.road_model == "sine" ? sineRoadModel(g.road_parameter) : firstOrderRoadModel(g.road_parameter);
  m.noise = NoiseWeights{g.noise_z_def, g.noise_zs_ddot, g.noise_road};
  SynthesisSettings& s = design.settings;
  s.scheduling = g.scheduling == "banded" ? Scheduling::kBanded : Scheduling::kPaperVertex;
  s.objective = g.objective == "fixed-hinf" ? Objective::kFixedHinf : Objective::kWeightedSum;
  s.rho_max = g.rho_max;
  s.rho_eps = g.scheduling == "banded" ? g.rho_eps : 0.0;
  s.decay_rate = g.decay_rate;
  s.max_pole_magnitude = g.max_pole_magnitude;
  s.theta = g.theta;
  s.gamma_inf = g.gamma_inf;
  design.vertex_rho = g.vertex_rho;
  design.vertex_gain = g.vertex_gain;
  design.trace_n = g.trace_n;
  design.gamma_inf = g.gamma_inf;
  return design;
}

}  // namespace lpvfe::lpv
