#include "lpvfe/lpv/observer_synthesis.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::lpv {
namespace {

using lmi::AffineMatrix;
using lmi::ZeroBlock;

// Diagonal coordinate scaling x~ = S x, y~ = W y, dw~ = dw / dw_scale (see the header, "Conditioning").
struct Scaling {
  Eigen::VectorXd s;  // state scale factors
  Eigen::VectorXd w;  // output scale factors
  double dw_scale = 1.0;
};

Scaling chooseScaling(const AugmentedModel& m, double force_reference) {
  const double z_ref = force_reference / m.corner.k_s;                 // m: deflection the full force makes
  const double omega = vehicle::quarterCarModes(m.corner).body;         // rad/s
  const double v_ref = omega * z_ref;                                   // m/s
  const int n = m.states();
  Scaling scaling;
  scaling.s = Eigen::VectorXd::Ones(n);
  scaling.s << 1.0 / z_ref, 1.0 / v_ref, 1.0 / z_ref, 1.0 / v_ref, 1.0, Eigen::VectorXd::Constant(n - 5, 1.0 / z_ref);
  // Road-model states after the height are its rates (sine model: z_r'), scaled like velocities.
  for (int i = 6; i < n; ++i) scaling.s(i) = 1.0 / v_ref;
  scaling.w = Eigen::Vector2d(1.0 / z_ref, 1.0 / (omega * v_ref));
  scaling.dw_scale = z_ref;
  return scaling;
}

// The model's matrices in scaled coordinates.
struct ScaledModel {
  Eigen::MatrixXd A0, A1, C0, C1, B_w, D_w, B_nu, D_nu;
  Eigen::RowVectorXd E;
};

ScaledModel scale(const AugmentedModel& m, const Scaling& sc) {
  const Eigen::MatrixXd S = sc.s.asDiagonal(), S_inv = sc.s.cwiseInverse().asDiagonal(), W = sc.w.asDiagonal();
  ScaledModel out;
  out.A0 = S * m.A0 * S_inv;
  out.A1 = S * m.A1 * S_inv;
  out.C0 = W * m.C0 * S_inv;
  out.C1 = W * m.C1 * S_inv;
  out.B_w = S * m.B_w * sc.dw_scale;
  out.D_w = W * m.D_w * sc.dw_scale;
  out.B_nu = S * m.B_nu;
  out.D_nu = W * m.D_nu;
  out.E = m.E * S_inv;
  return out;
}

void validate(const SynthesisSettings& s) {
  std::ostringstream message;
  if (!(s.rho_max > 0.0)) message << "rho_max must be > 0 N, got " << s.rho_max;
  else if (s.scheduling == Scheduling::kBanded && !(s.rho_eps > 0.0 && s.rho_eps < s.rho_max))
    message << "rho_eps must lie in (0, rho_max = " << s.rho_max << ") N, got " << s.rho_eps;
  else if (!(s.decay_rate >= 0.0)) message << "decay_rate must be >= 0 1/s, got " << s.decay_rate;
  else if (!(s.max_pole_magnitude >= 0.0)) message << "max_pole_magnitude must be >= 0 rad/s, got " << s.max_pole_magnitude;
  else if (s.max_pole_magnitude > 0.0 && s.max_pole_magnitude <= s.decay_rate)
    message << "max_pole_magnitude (" << s.max_pole_magnitude << " rad/s) must exceed decay_rate (" << s.decay_rate << ")";
  else if (s.objective == Objective::kFixedHinf && !(s.gamma_inf > 0.0))
    message << "gamma_inf must be > 0 1/m, got " << s.gamma_inf;
  else if (s.objective == Objective::kWeightedSum && !(s.theta > 0.0 && s.theta < 1.0))
    message << "theta must lie in (0, 1), got " << s.theta;
  if (!message.str().empty()) throw std::invalid_argument("observer synthesis: " + message.str());
}

}  // namespace

std::string toString(Scheduling scheduling) {
  return scheduling == Scheduling::kBanded ? "banded" : "paper-vertex";
}
std::string toString(Objective objective) {
  return objective == Objective::kFixedHinf ? "fixed-hinf" : "weighted-sum";
}

bool ObserverDesign::alphaFrozen(double rho) const {
  return settings.scheduling == Scheduling::kBanded && std::abs(rho) < settings.rho_eps;
}

Eigen::MatrixXd ObserverDesign::gain(double rho) const {
  const double r = std::clamp(rho, -settings.rho_max, settings.rho_max);
  if (settings.scheduling == Scheduling::kPaperVertex) {
    // eq (49): linear interpolation between L_min (rho_min) and L_max (rho_max).
    const double lambda = (r - vertex_rho[0]) / (vertex_rho[1] - vertex_rho[0]);
    return (1.0 - lambda) * vertex_gain[0] + lambda * vertex_gain[1];
  }
  Eigen::MatrixXd L = vertex_gain[0];
  if (alphaFrozen(r)) {
    L.row(model.alpha_index).setZero();
  } else if (r < 0.0) {
    L = model.T * L;
  }
  return L;
}

std::string ObserverDesign::guarantee() const {
  std::ostringstream text;
  if (settings.scheduling == Scheduling::kBanded) {
    text << "Banded design: for every rho with " << settings.rho_eps << " N <= |rho| <= " << settings.rho_max
         << " N, frozen or varying arbitrarily fast (sign changes included: P commutes with T), the estimation error"
         << " decays at least at rate beta = " << settings.decay_rate << " 1/s, ||T_{e_alpha nu}||_2^2 < "
         << trace_n << " and ||T_{e_alpha dw}||_inf < " << gamma_inf << " 1/m. For |rho| < " << settings.rho_eps
         << " N the alpha estimate is frozen (held); the other error states keep decaying at rate beta.";
  } else {
    text << "Paper vertex design: the LMIs hold at rho = " << vertex_rho[0] << " N and " << vertex_rho[1]
         << " N only. Between the vertices nothing is guaranteed (the conditions are quadratic in rho), and at"
         << " rho = 0 the alpha mode is unobservable: A_a - L C_a has an eigenvalue at 0 whatever L is. Bounds at"
         << " the vertices: ||T_{e_alpha nu}||_2^2 < " << trace_n << ", ||T_{e_alpha dw}||_inf < " << gamma_inf
         << " 1/m, decay rate " << settings.decay_rate << " 1/s.";
  }
  return text.str();
}

namespace {
ObserverDesign solveDesign(const AugmentedModel& model, double force_max, const SynthesisSettings& settings);
}  // namespace

ObserverDesign synthesizeObserver(const AugmentedModel& model, double force_max, const SynthesisSettings& requested) {
  if (!(force_max > 0.0)) throw std::invalid_argument("observer synthesis: force_max must be > 0 N, got " + std::to_string(force_max));
  SynthesisSettings settings = requested;
  if (settings.rho_max == 0.0) settings.rho_max = force_max;
  if (settings.rho_eps == 0.0) settings.rho_eps = 0.1 * settings.rho_max;
  double reachable = 0.0;
  if (settings.objective == Objective::kFixedHinf && settings.gamma_inf == 0.0) {
    if (!(settings.gamma_inf_factor > 1.0))
      throw std::invalid_argument("observer synthesis: gamma_inf_factor must be > 1, got " + std::to_string(settings.gamma_inf_factor));
    SynthesisSettings first = settings;
    first.objective = Objective::kWeightedSum;
    first.theta = 1e-4;
    const ObserverDesign lowest = solveDesign(model, force_max, first);
    if (!lowest.ok()) return lowest;  // its summary says why
    reachable = lowest.gamma_inf;
    settings.gamma_inf = settings.gamma_inf_factor * reachable;
  }
  ObserverDesign design = solveDesign(model, force_max, settings);
  design.gamma_inf_minimum = reachable;
  return design;
}

namespace {
ObserverDesign solveDesign(const AugmentedModel& model, double force_max, const SynthesisSettings& settings) {
  validate(settings);
  const int n = model.states();
  const int outputs = static_cast<int>(model.C0.rows());
  const int noise_inputs = static_cast<int>(model.B_nu.cols());
  const Scaling scaling = chooseScaling(model, settings.force_reference > 0.0 ? settings.force_reference : force_max);
  const ScaledModel m = scale(model, scaling);

  lmi::Problem problem;
  // P: full symmetric for the paper's design; for the banded design block-diagonal in (non-alpha, alpha)
  // so that T P T = P.
  AffineMatrix P;
  if (settings.scheduling == Scheduling::kBanded) {
    Eigen::MatrixXd select_rest = Eigen::MatrixXd::Zero(n - 1, n);
    for (int i = 0, row = 0; i < n; ++i) {
      if (i != model.alpha_index) select_rest(row++, i) = 1.0;
    }
    Eigen::MatrixXd select_alpha = Eigen::MatrixXd::Zero(1, n);
    select_alpha(0, model.alpha_index) = 1.0;
    const auto P_rest = problem.symmetric(n - 1, "P_rest");
    const auto p_alpha = problem.symmetric(1, "p_alpha");
    P = AffineMatrix(select_rest.transpose()) * P_rest * AffineMatrix(select_rest) +
        AffineMatrix(select_alpha.transpose()) * p_alpha * AffineMatrix(select_alpha);
  } else {
    P = problem.symmetric(n, "P");
  }
  const auto N = problem.symmetric(noise_inputs, "N");

  std::vector<double> vertices;
  std::vector<AffineMatrix> Q_at_vertex;
  if (settings.scheduling == Scheduling::kBanded) {
    vertices = {settings.rho_eps, settings.rho_max};
    const auto Q = problem.full(n, outputs, "Q");
    Q_at_vertex = {Q, Q};
  } else {
    vertices = {-settings.rho_max, settings.rho_max};
    Q_at_vertex = {problem.full(n, outputs, "Q_min"), problem.full(n, outputs, "Q_max")};
  }

  AffineMatrix g;
  if (settings.objective == Objective::kFixedHinf) {
    g = AffineMatrix(Eigen::MatrixXd::Constant(1, 1, settings.gamma_inf * scaling.dw_scale));
  } else {
    g = problem.scalar("gamma_inf");
  }
  const Eigen::MatrixXd I_out = Eigen::MatrixXd::Identity(1, 1);
  const AffineMatrix E(m.E);

  problem.addPositiveDefinite(P, "P > 0");
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const double rho = vertices[k];
    const std::string at = " at rho = " + std::to_string(rho);
    const Eigen::MatrixXd A = m.A0 + rho * m.A1, C = m.C0 + rho * m.C1;
    const AffineMatrix& Q = Q_at_vertex[k];
    const AffineMatrix PA_QC = P * AffineMatrix(A) - Q * AffineMatrix(C);
    const AffineMatrix H = lmi::He(PA_QC);
    problem.addNegativeDefinite(lmi::block({{H, transpose(E)}, {E, AffineMatrix(-I_out)}}), "H2 output" + at);
    const AffineMatrix noise_gain = P * AffineMatrix(m.B_nu) - Q * AffineMatrix(m.D_nu);
    problem.addPositiveDefinite(lmi::block({{N, transpose(noise_gain)}, {noise_gain, P}}), "H2 input" + at);
    const AffineMatrix disturbance_gain = P * AffineMatrix(m.B_w) - Q * AffineMatrix(m.D_w);
    problem.addNegativeDefinite(
        lmi::block({{H, disturbance_gain, transpose(E)},
                    {transpose(disturbance_gain), -1.0 * g, ZeroBlock{}},
                    {E, ZeroBlock{}, -1.0 * g}}),
        "H-inf" + at);
    if (settings.decay_rate > 0.0) problem.addNegativeDefinite(H + (2.0 * settings.decay_rate) * P, "decay rate" + at);
    if (settings.max_pole_magnitude > 0.0) {
      const double r = settings.max_pole_magnitude;
      problem.addNegativeDefinite(lmi::block({{-r * P, PA_QC}, {transpose(PA_QC), -r * P}}), "pole magnitude" + at);
    }
  }
  if (settings.objective == Objective::kFixedHinf) {
    problem.minimize(lmi::trace(N));
  } else {
    // g is in scaled units; its physical value is g / dw_scale, which is what the weight applies to.
    problem.minimize(settings.theta * lmi::trace(N) + ((1.0 - settings.theta) / scaling.dw_scale) * g);
  }

  ObserverDesign design;
  design.model = model;
  design.settings = settings;
  design.vertex_rho = vertices;
  design.summary = problem.solve(settings.solver);
  if (design.summary.x.size() == 0) return design;

  const Eigen::MatrixXd P_scaled = problem.value(P, design.summary);
  const Eigen::MatrixXd S = scaling.s.asDiagonal(), W = scaling.w.asDiagonal();
  design.P = S * P_scaled * S;  // x~' P~ x~ = x' (S P~ S) x
  for (const AffineMatrix& Q : Q_at_vertex) {
    const Eigen::MatrixXd L_scaled = P_scaled.ldlt().solve(problem.value(Q, design.summary));
    design.vertex_gain.push_back(scaling.s.cwiseInverse().asDiagonal() * L_scaled * W);  // L = S^-1 L~ W
  }
  design.trace_n = problem.value(lmi::trace(N), design.summary)(0, 0);
  design.gamma_inf = problem.value(g, design.summary)(0, 0) / scaling.dw_scale;
  return design;
}
}  // namespace

std::vector<ParetoPoint> paretoSweep(const AugmentedModel& model, double force_max, SynthesisSettings settings,
                                     int points) {
  if (points < 2) throw std::invalid_argument("Pareto sweep: need at least 2 points, got " + std::to_string(points));
  settings.objective = Objective::kWeightedSum;
  std::vector<ParetoPoint> front;
  for (int i = 0; i < points; ++i) {
    settings.theta = (i + 0.5) / points;  // midpoints of equal intervals of (0, 1)
    const ObserverDesign design = synthesizeObserver(model, force_max, settings);
    front.push_back({settings.theta, design.trace_n, design.gamma_inf, design.ok(), lmi::toString(design.summary.status)});
  }
  return front;
}

}  // namespace lpvfe::lpv
