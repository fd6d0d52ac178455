#include "lpvfe/lpv/observer_synthesis.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lpvfe/lpv/certified_bounds.h"
#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::lpv {
namespace {

using lmi::AffineMatrix;
using lmi::ZeroBlock;

using Scaling = SynthesisScaling;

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
  Eigen::MatrixXd E;  // the performance output: the alpha row, or I (kAllStates)
};

ScaledModel scale(const AugmentedModel& m, const Scaling& sc, io::PerformanceOutput output) {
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
  // kAllStates: E = I here, i.e. every error state relative to its reference (alpha's scale is 1).
  out.E = output == io::PerformanceOutput::kAllStates ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(m.states(), m.states()))
                                                      : Eigen::MatrixXd(m.E * S_inv);
  return out;
}

void validate(const SynthesisSettings& s) {
  std::ostringstream message;
  if (!(s.rho_max > 0.0)) message << "rho_max must be > 0 N, got " << s.rho_max;
  else if (s.scheduling == Scheduling::kBanded && !(s.rho_eps > 0.0 && s.rho_eps < s.rho_max))
    message << "rho_eps must lie in (0, rho_max = " << s.rho_max << ") N, got " << s.rho_eps;
  else if (s.scheduling == Scheduling::kBanded && s.rho_eps < 1e-6 * s.rho_max)
    message << "rho_eps (" << s.rho_eps << " N) is below 1e-6 rho_max: the design interval [rho_eps, rho_max] would reach rho = 0, where alpha is unobservable";
  else if (!(s.decay_rate >= 0.0)) message << "decay_rate must be >= 0 1/s, got " << s.decay_rate;
  else if (!(s.max_pole_magnitude >= 0.0)) message << "max_pole_magnitude must be >= 0 rad/s, got " << s.max_pole_magnitude;
  else if (s.max_pole_magnitude > 0.0 && s.pole_disk_center == 0.0 && s.max_pole_magnitude <= s.decay_rate)
    message << "max_pole_magnitude (" << s.max_pole_magnitude << " rad/s) must exceed decay_rate (" << s.decay_rate << ")";
  else if (!(s.pole_disk_center >= 0.0) || (s.pole_disk_center > 0.0 && !(s.max_pole_magnitude > 0.0)))
    message << "pole_disk_center must be >= 0 1/s and needs max_pole_magnitude > 0 (the disk's radius), got "
            << s.pole_disk_center;
  else if (s.max_pole_magnitude > 0.0 && s.pole_disk_center + s.max_pole_magnitude <= s.decay_rate)
    message << "the pole disk |lambda + " << s.pole_disk_center << "| <= " << s.max_pole_magnitude
            << " lies right of -decay_rate (" << s.decay_rate << " 1/s): no eigenvalue can be in both";
  else if (!(s.min_damping_ratio >= 0.0 && s.min_damping_ratio < 1.0))
    message << "min_damping_ratio must lie in [0, 1), got " << s.min_damping_ratio;
  else if (s.objective == Objective::kFixedHinf && !(s.gamma_inf >= 0.0))
    message << "gamma_inf must be >= 0 1/m (0: automatic), got " << s.gamma_inf;
  else if (s.objective == Objective::kFixedHinf && s.gamma_inf == 0.0 && !(s.gamma_inf_factor > 1.0))
    message << "gamma_inf_factor must be > 1, got " << s.gamma_inf_factor;
  else if (!(s.solver.margin > 0.0)) message << "margin must be > 0 (the decay LMI's strictness), got " << s.solver.margin;
  else if (s.objective == Objective::kWeightedSum && !(s.theta > 0.0 && s.theta < 1.0))
    message << "theta must lie in (0, 1), got " << s.theta;
  if (!message.str().empty()) throw std::invalid_argument("observer synthesis: " + message.str());
}

}  // namespace

SynthesisScaling synthesisScaling(const AugmentedModel& model, double force_reference) {
  if (!(force_reference > 0.0)) throw std::invalid_argument("synthesis scaling: force_reference must be > 0 N");
  return chooseScaling(model, force_reference);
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

std::string ObserverDesign::certifiedNote() const {
  if (!certified.ok()) return "";
  std::ostringstream text;
  text << " (each certified for these gains with its own Lyapunov matrix; the synthesis's shared one gave trace(N) = "
       << trace_n << ", gamma_inf = " << gamma_inf << " 1/m)";
  return text.str();
}

std::string ObserverDesign::guarantee() const {
  std::ostringstream text;
  if (settings.scheduling == Scheduling::kBanded) {
    text << "Banded design: for every rho with " << settings.rho_eps << " N <= |rho| <= " << settings.rho_max
         << " N, frozen or varying arbitrarily fast (sign changes included: P commutes with T), the estimation error"
         << " decays at least at rate beta = " << settings.decay_rate << " 1/s, ||T_{e_alpha nu}||_2^2 <= "
         << h2Bound() * h2Bound() << " and ||T_{e_alpha dw}||_inf <= " << hinfBound() << " 1/m" << certifiedNote()
         << ". For |rho| < " << settings.rho_eps
         << " N the alpha estimate is frozen (held); the other error states keep decaying at rate beta.";
  } else {
    text << "Paper vertex design: the LMIs hold at rho = " << vertex_rho[0] << " N and " << vertex_rho[1]
         << " N only. Between the vertices nothing is guaranteed (the conditions are quadratic in rho), and at"
         << " rho = 0 the alpha mode is unobservable: A_a - L C_a has an eigenvalue at 0 whatever L is. Bounds at"
         << " the vertices: ||T_{e_alpha nu}||_2^2 <= " << h2Bound() * h2Bound() << ", ||T_{e_alpha dw}||_inf <= "
         << hinfBound() << " 1/m" << certifiedNote() << ", decay rate " << settings.decay_rate << " 1/s.";
  }
  return text.str();
}

namespace {

enum class SolveKind {
  kH2Only,      // no H-inf LMI: minimise trace(N) (the smallest reachable trace(N))
  // Minimise g without the H2 input LMI (N free): the smallest level of the mixed problem (attained for
  // kAllStates; for the alpha output an infimum 0 that is not attained, so not solved there: header).
  kHinfMinimum,
  kFixedLevel,  // g fixed, minimise trace(N)
  kWeightedSum,  // g a variable, minimise theta trace(N) + (1 - theta) g
  // Feasibility of the decay and pole LMIs alone. They are homogeneous in (P, Q), so P >= I normalises
  // them without a margin, and CSDP can prove infeasibility (the right-hand side is not 0).
  kConstraintsOnly
};

// The pole-region LMIs beyond the decay half-plane at one design point, X = P A_a - Q C_a (header):
// the disk |lambda + c| <= r and the damping sector. Non-strict: with the strict decay LMI, P > 0.
void addPoleRegions(lmi::Problem& problem, const SynthesisSettings& settings, const AffineMatrix& P,
                    const AffineMatrix& X, const std::string& at) {
  if (settings.max_pole_magnitude > 0.0) {
    const double r = settings.max_pole_magnitude, c = settings.pole_disk_center;
    const AffineMatrix shifted = c > 0.0 ? X + c * P : X;
    problem.addNegativeDefinite(lmi::block({{-r * P, shifted}, {transpose(shifted), -r * P}}),
                                (c > 0.0 ? "pole disk" : "pole magnitude") + at, 0.0);
  }
  if (settings.min_damping_ratio > 0.0) {
    const double t = std::acos(settings.min_damping_ratio);
    const AffineMatrix sym = lmi::He(X), skew = X - transpose(X);
    problem.addNegativeDefinite(lmi::block({{std::sin(t) * sym, std::cos(t) * skew},
                                            {std::cos(t) * transpose(skew), std::sin(t) * sym}}),
                                "damping sector" + at, 0.0);
  }
}

// One synthesis SDP and its variables, in the scaled coordinates.
struct SynthesisLmis {
  lmi::Problem problem;
  AffineMatrix P, N, g;
  std::vector<AffineMatrix> Q_at_vertex;
  std::vector<double> vertices;
};

SynthesisLmis buildLmis(const AugmentedModel& model, const ScaledModel& m, const Scaling& scaling,
                        const SynthesisSettings& settings, SolveKind kind) {
  const int n = model.states();
  const int outputs = static_cast<int>(model.C0.rows());
  const int noise_inputs = static_cast<int>(model.B_nu.cols());
  SynthesisLmis lmis;
  lmi::Problem& problem = lmis.problem;
  // P: full symmetric for the paper's design; for the banded design block-diagonal in (non-alpha, alpha)
  // so that T P T = P.
  if (settings.scheduling == Scheduling::kBanded) {
    Eigen::MatrixXd select_rest = Eigen::MatrixXd::Zero(n - 1, n);
    for (int i = 0, row = 0; i < n; ++i) {
      if (i != model.alpha_index) select_rest(row++, i) = 1.0;
    }
    Eigen::MatrixXd select_alpha = Eigen::MatrixXd::Zero(1, n);
    select_alpha(0, model.alpha_index) = 1.0;
    const auto P_rest = problem.symmetric(n - 1, "P_rest");
    const auto p_alpha = problem.symmetric(1, "p_alpha");
    lmis.P = AffineMatrix(select_rest.transpose()) * P_rest * AffineMatrix(select_rest) +
             AffineMatrix(select_alpha.transpose()) * p_alpha * AffineMatrix(select_alpha);
  } else {
    lmis.P = problem.symmetric(n, "P");
  }
  if (kind != SolveKind::kHinfMinimum) lmis.N = problem.symmetric(noise_inputs, "N");
  if (settings.scheduling == Scheduling::kBanded) {
    lmis.vertices = {settings.rho_eps, settings.rho_max};
    const auto Q = problem.full(n, outputs, "Q");
    lmis.Q_at_vertex = {Q, Q};
  } else {
    lmis.vertices = {-settings.rho_max, settings.rho_max};
    lmis.Q_at_vertex = {problem.full(n, outputs, "Q_min"), problem.full(n, outputs, "Q_max")};
  }
  if (kind == SolveKind::kFixedLevel) {
    lmis.g = AffineMatrix(Eigen::MatrixXd::Constant(1, 1, settings.gamma_inf * scaling.dw_scale));
  } else if (kind == SolveKind::kWeightedSum || kind == SolveKind::kHinfMinimum) {
    lmis.g = problem.scalar("gamma_inf");
  }
  const int performance_outputs = static_cast<int>(m.E.rows());
  const Eigen::MatrixXd I_out = Eigen::MatrixXd::Identity(performance_outputs, performance_outputs);
  const AffineMatrix E(m.E);
  const AffineMatrix& P = lmis.P;
  const AffineMatrix& N = lmis.N;
  // g I over the performance outputs (the H-inf LMI's output block), as sum_i e_i g e_i^T.
  AffineMatrix level_times_identity;
  if (kind == SolveKind::kFixedLevel || kind == SolveKind::kWeightedSum || kind == SolveKind::kHinfMinimum) {
    level_times_identity = AffineMatrix::zero(performance_outputs, performance_outputs);
    for (int i = 0; i < performance_outputs; ++i) {
      const Eigen::MatrixXd unit = Eigen::MatrixXd::Identity(performance_outputs, performance_outputs).col(i);
      level_times_identity = level_times_identity + AffineMatrix(unit) * lmis.g * AffineMatrix(Eigen::MatrixXd(unit.transpose()));
    }
  }

  if (kind == SolveKind::kConstraintsOnly) {
    problem.addPositiveDefinite(P - AffineMatrix(Eigen::MatrixXd::Identity(n, n)), "P >= I", 0.0);
    for (std::size_t k = 0; k < lmis.vertices.size(); ++k) {
      const double rho = lmis.vertices[k];
      const std::string at = " at rho = " + std::to_string(rho);
      const AffineMatrix PA_QC = P * AffineMatrix(m.A0 + rho * m.A1) - lmis.Q_at_vertex[k] * AffineMatrix(m.C0 + rho * m.C1);
      problem.addNegativeDefinite(lmi::He(PA_QC) + (2.0 * settings.decay_rate) * P, "decay rate" + at, 0.0);
      addPoleRegions(problem, settings, P, PA_QC, at);
    }
    return lmis;
  }
  // Strictness (header): the decay LMI carries the margin, every other LMI is non-strict (margin 0).
  problem.addPositiveDefinite(P, "P >= 0", 0.0);
  for (std::size_t k = 0; k < lmis.vertices.size(); ++k) {
    const double rho = lmis.vertices[k];
    const std::string at = " at rho = " + std::to_string(rho);
    const Eigen::MatrixXd A = m.A0 + rho * m.A1, C = m.C0 + rho * m.C1;
    const AffineMatrix& Q = lmis.Q_at_vertex[k];
    const AffineMatrix PA_QC = P * AffineMatrix(A) - Q * AffineMatrix(C);
    const AffineMatrix H = lmi::He(PA_QC);
    // The H2 output LMI constrains P and Q (it is not implied by the H-inf LMI for a level above 1 in the
    // scaled units), so the smallest level keeps it; the input LMI only defines N, which can always grow.
    problem.addNegativeDefinite(lmi::block({{H, transpose(E)}, {E, AffineMatrix(-I_out)}}), "H2 output" + at, 0.0);
    if (kind != SolveKind::kHinfMinimum) {
      const AffineMatrix noise_gain = P * AffineMatrix(m.B_nu) - Q * AffineMatrix(m.D_nu);
      problem.addPositiveDefinite(lmi::block({{N, transpose(noise_gain)}, {noise_gain, P}}), "H2 input" + at, 0.0);
    }
    if (kind != SolveKind::kH2Only) {
      const AffineMatrix disturbance_gain = P * AffineMatrix(m.B_w) - Q * AffineMatrix(m.D_w);
      problem.addNegativeDefinite(
          lmi::block({{H, disturbance_gain, transpose(E)},
                      {transpose(disturbance_gain), -1.0 * lmis.g, ZeroBlock{}},
                      {E, ZeroBlock{}, -1.0 * level_times_identity}}),
          "H-inf" + at, 0.0);
    }
    // The one strict LMI (beta = 0 included: then it is the Lyapunov inequality H_k < 0).
    problem.addNegativeDefinite(H + (2.0 * settings.decay_rate) * P, "decay rate" + at);
    addPoleRegions(problem, settings, P, PA_QC, at);
  }
  if (kind == SolveKind::kHinfMinimum) {
    problem.minimize(lmis.g);
  } else if (kind == SolveKind::kWeightedSum) {
    // g is in scaled units; its physical value is g / dw_scale, which is what the weight applies to.
    problem.minimize(settings.theta * lmi::trace(N) + ((1.0 - settings.theta) / scaling.dw_scale) * lmis.g);
  } else {
    problem.minimize(lmi::trace(N));
  }
  return lmis;
}

// Counts the solves and hands each problem to the hook before solving it.
struct SolveRun {
  const SolveHook& hook;
  int solves = 0;
};

ObserverDesign solveOnce(const AugmentedModel& model, const SynthesisSettings& settings, SolveKind kind,
                         const std::string& what, SolveRun& run) {
  validate(settings);
  const Scaling scaling = chooseScaling(model, settings.force_reference);
  const ScaledModel m = scale(model, scaling, settings.performance_output);
  const SynthesisLmis lmis = buildLmis(model, m, scaling, settings, kind);
  ++run.solves;
  if (run.hook) run.hook(std::to_string(run.solves) + "-" + what, lmis.problem, settings.solver);

  ObserverDesign design;
  design.model = model;
  design.settings = settings;
  design.vertex_rho = lmis.vertices;
  design.summary = lmis.problem.solve(settings.solver);
  design.solves = run.solves;
  if (design.summary.x.size() == 0) return design;

  const Eigen::MatrixXd P_scaled = lmis.problem.value(lmis.P, design.summary);
  const Eigen::MatrixXd S = scaling.s.asDiagonal(), W = scaling.w.asDiagonal();
  design.P = S * P_scaled * S;  // x~' P~ x~ = x' (S P~ S) x
  for (const AffineMatrix& Q : lmis.Q_at_vertex) {
    const Eigen::MatrixXd L_scaled = P_scaled.ldlt().solve(lmis.problem.value(Q, design.summary));
    design.vertex_gain.push_back(scaling.s.cwiseInverse().asDiagonal() * L_scaled * W);  // L = S^-1 L~ W
  }
  if (kind == SolveKind::kConstraintsOnly) return design;
  design.trace_n = kind == SolveKind::kHinfMinimum ? std::numeric_limits<double>::infinity()
                                                    : lmis.problem.value(lmi::trace(lmis.N), design.summary)(0, 0);
  design.gamma_inf = kind == SolveKind::kH2Only
                         ? std::numeric_limits<double>::infinity()
                         : lmis.problem.value(lmis.g, design.summary)(0, 0) / scaling.dw_scale;
  return design;
}

std::string text(double value) {
  std::ostringstream out;
  out << std::setprecision(4) << value;
  return out.str();
}

// What failed, in one sentence, for a design whose solve failed: the constraints alone (H2-only) or the level.
std::string diagnose(const AugmentedModel& model, const SynthesisSettings& settings, const ObserverDesign& failed,
                     double level_minimum, SolveRun& run) {
  const std::string solver = " (CSDP: " + lmi::toString(failed.summary.status) + ")";
  const std::string where = settings.scheduling == Scheduling::kBanded
                                ? "on [" + text(settings.rho_eps) + ", " + text(settings.rho_max) + "] N"
                                : "at rho = +-" + text(settings.rho_max) + " N";
  const std::string constraints = "decay_rate " + text(settings.decay_rate) + " 1/s with max_pole_magnitude " +
                                  (settings.max_pole_magnitude > 0.0 ? text(settings.max_pole_magnitude) + " rad/s" : "off") +
                                  (settings.pole_disk_center > 0.0 ? " (disk centred at -" + text(settings.pole_disk_center) + " 1/s)" : "") +
                                  (settings.min_damping_ratio > 0.0 ? " and min_damping_ratio " + text(settings.min_damping_ratio) : "");
  const ObserverDesign alone = solveOnce(model, settings, SolveKind::kConstraintsOnly, "diagnosis-decay-pole", run);
  if (alone.summary.status == lmi::SolveStatus::kInfeasible) {
    return constraints + " cannot be met " + where + " for this vehicle (CSDP proved the decay and pole LMIs " +
           "infeasible): lower decay_rate or raise max_pole_magnitude";
  }
  const ObserverDesign h2 = solveOnce(model, settings, SolveKind::kH2Only, "diagnosis-h2-only", run);
  if (!h2.ok()) {
    return "no design found: the H2-only solve failed" + std::string(" (CSDP: ") + lmi::toString(h2.summary.status) +
           "; the decay and pole LMIs alone: " + lmi::toString(alone.summary.status) + ") for " + constraints + " " + where;
  }
  if (settings.objective == Objective::kFixedHinf && level_minimum > 0.0) {
    return "gamma_inf " + text(settings.gamma_inf) + " 1/m could not be certified" + solver +
           (settings.gamma_inf < level_minimum ? ": it is below the smallest reachable level " + text(level_minimum) + " 1/m"
                                               : ": the smallest reachable level is " + text(level_minimum) + " 1/m") +
           " for performance_output all-states under " + constraints + " " + where + "; raise gamma_inf";
  }
  if (settings.objective == Objective::kFixedHinf) {
    return "gamma_inf " + text(settings.gamma_inf) + " 1/m could not be certified" + solver + " although " + constraints +
           " is feasible (trace(N) >= " + text(h2.trace_n) + "): every level > 0 is reachable in exact arithmetic, but " +
           "a small level makes the certificate ill-conditioned (trace(N) grows like 1/gamma_inf); raise gamma_inf";
  }
  return "the weighted-sum solve failed" + solver + " although " + constraints + " is feasible (trace(N) >= " +
         text(h2.trace_n) + "): move theta away from 0 or 1";
}

}  // namespace

ObserverDesign synthesizeObserver(const AugmentedModel& model, double force_max, const SynthesisSettings& requested,
                                  const SolveHook& hook) {
  if (!(force_max > 0.0)) throw std::invalid_argument("observer synthesis: force_max must be > 0 N, got " + std::to_string(force_max));
  SynthesisSettings settings = requested;
  if (settings.rho_max == 0.0) settings.rho_max = force_max;
  if (settings.rho_eps == 0.0) settings.rho_eps = 0.1 * settings.rho_max;
  if (settings.force_reference == 0.0) settings.force_reference = force_max;
  validate(settings);
  SolveRun run{hook};
  // The smallest reachable H-inf level: attained only when the H-inf LMI weighs every state (header); for
  // the alpha output the infimum 0.
  double level_minimum = 0.0;
  if (settings.performance_output == io::PerformanceOutput::kAllStates) {
    const ObserverDesign smallest = solveOnce(model, settings, SolveKind::kHinfMinimum, "hinf-minimum", run);
    if (smallest.ok()) level_minimum = smallest.gamma_inf;  // else the solves below fail and are diagnosed
  }
  const auto finish = [&](ObserverDesign design) {
    design.solves = run.solves;
    design.gamma_inf_minimum = level_minimum;
    if (!design.ok() && design.failure.empty()) design.failure = diagnose(model, design.settings, design, level_minimum, run);
    if (design.ok()) {
      // The delivered gains' own bounds (certified_bounds.h), counted and exported like the other solves.
      const SolveHook counted = [&run](const std::string& name, const lmi::Problem& problem, const lmi::SolverOptions& options) {
        ++run.solves;
        if (run.hook) run.hook(std::to_string(run.solves) + "-" + name, problem, options);
      };
      design.certified = certifyBounds(design, counted);
    }
    design.solves = run.solves;
    return design;
  };
  if (settings.objective != Objective::kFixedHinf || settings.gamma_inf > 0.0) {
    return finish(solveOnce(model, settings, settings.objective == Objective::kFixedHinf ? SolveKind::kFixedLevel : SolveKind::kWeightedSum,
                            "design", run));
  }

  // Automatic level: the knee of trace(N)(g) ~ trace(N)_min + c / g (header).
  const ObserverDesign h2 = solveOnce(model, settings, SolveKind::kH2Only, "h2-only", run);
  if (!h2.ok()) return finish(h2);
  const double minimum = h2.trace_n;
  if (!(minimum > 0.0)) {
    ObserverDesign failed = h2;
    failed.summary.status = lmi::SolveStatus::kNumericalFailure;
    failed.failure = "trace(N) is 0 (all noise weights are 0), so the automatic gamma_inf is undefined: set synthesis.gamma_inf";
    return finish(failed);
  }
  const double target = settings.gamma_inf_factor * minimum;
  const Scaling scaling = chooseScaling(model, settings.force_reference);
  // trace(N)(g) is nonincreasing in g: bracket the level where it crosses the target (decades from 1 in the
  // scaled units), then regula falsi (Illinois) on log trace(N) against log g until the upper end has
  // trace(N) within 0.3 % below the target (about 0.6 % in g: the front's slope is about -1/2 there) or
  // the bracket is 0.5 % wide.
  std::optional<ObserverDesign> best;  // the smallest level found with trace(N) <= target
  ObserverDesign last;
  const auto traceAt = [&](double level) -> double {  // +inf where the level cannot be certified
    SynthesisSettings at = settings;
    at.gamma_inf = level;
    last = solveOnce(model, at, SolveKind::kFixedLevel, "level", run);
    if (!last.ok()) return std::numeric_limits<double>::infinity();
    if (last.trace_n <= target && (!best || level < best->gamma_inf)) best = last;
    return last.trace_n;
  };
  // From 1 in the scaled units, or just above the smallest reachable level when there is one (below it
  // nothing is feasible, and an infeasible lower end would stop the refinement at a decade's precision).
  double lo = std::max(1.0 / scaling.dw_scale, 1.02 * level_minimum), hi = lo;
  double f_lo = traceAt(lo), f_hi = f_lo;
  for (int step = 0; step < 8 && f_hi > target; ++step) {  // upwards until trace(N) <= target
    lo = hi, f_lo = f_hi;
    hi *= 10.0;
    f_hi = traceAt(hi);
  }
  for (int step = 0; step < 8 && f_lo <= target; ++step) {  // downwards until trace(N) > target
    hi = lo, f_hi = f_lo;
    lo /= 10.0;
    f_lo = traceAt(lo);
  }
  if (f_hi <= target && f_lo > target && std::isfinite(f_lo)) {
    const auto residual = [&](double f) { return std::log(f / target); };
    double r_lo = residual(f_lo), r_hi = residual(f_hi);
    int side = 0;
    for (int step = 0; step < 20 && hi / lo > 1.005 && r_hi < -std::log(1.003); ++step) {
      const double u = (std::log(lo) * r_hi - std::log(hi) * r_lo) / (r_hi - r_lo);
      const double level = std::clamp(std::exp(u), lo * 1.0005, hi / 1.0005);
      const double f = traceAt(level);
      if (!std::isfinite(f)) break;
      if (f > target) {
        lo = level, r_lo = residual(f);
        if (side == -1) r_hi /= 2.0;  // Illinois: halve the stale end's weight
        side = -1;
      } else {
        hi = level, r_hi = residual(f);
        if (side == 1) r_lo /= 2.0;
        side = 1;
      }
    }
  }
  if (!best) return finish(last);
  ObserverDesign design = *best;
  design.trace_n_minimum = minimum;
  return finish(design);
}

std::vector<ParetoPoint> paretoSweep(const AugmentedModel& model, double force_max, SynthesisSettings settings,
                                     int points) {
  if (points < 2) throw std::invalid_argument("Pareto sweep: need at least 2 points, got " + std::to_string(points));
  settings.objective = Objective::kWeightedSum;
  std::vector<ParetoPoint> front;
  for (int i = 0; i < points; ++i) {
    settings.theta = paretoTheta(i, points);
    ObserverDesign design = synthesizeObserver(model, force_max, settings);
    const std::string status = design.ok() || design.failure.empty() ? lmi::toString(design.summary.status) : design.failure;
    front.push_back({settings.theta, design.trace_n, design.gamma_inf, design.ok(), status, std::move(design)});
  }
  return front;
}

}  // namespace lpvfe::lpv
