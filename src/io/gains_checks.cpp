// Content checks of a gains file. See gains_checks.h.
#include "lpvfe/io/gains_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"
#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::io {
namespace {

[[noreturn]] void fail(const GainsFile& g, const std::string& key, const std::string& what) {
  throw InputError(g.source + ": key '" + key + "' " + what);
}

void checkEntries(const GainsFile& g, const std::string& key, const Eigen::MatrixXd& M, const std::string& which = "") {
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) {
      const double x = M(i, j);
      if (std::isfinite(x) && std::abs(x) <= kMaxGainsEntry) continue;
      fail(g, key, which + "row " + std::to_string(i + 1) + ", column " + std::to_string(j + 1) + " is " + numberText(x) +
                       (std::isfinite(x) ? ", beyond " + numberText(kMaxGainsEntry) + " (a corrupted file?)" : ": not a number"));
    }
  }
}

void checkList(const GainsFile& g, const std::string& key, const std::vector<Eigen::MatrixXd>& list) {
  for (std::size_t k = 0; k < list.size(); ++k) checkEntries(g, key, list[k], "entry " + std::to_string(k + 1) + ", ");
}

void checkRange(const GainsFile& g, const std::string& key, double value, double low, double high, const std::string& unit) {
  if (value >= low && value <= high) return;
  fail(g, key, "is " + numberText(value) + " " + unit + "; a plausible value lies in [" + numberText(low) + ", " +
                   numberText(high) + "] " + unit);
}

void checkPhysical(const GainsFile& g) {
  const auto& c = g.vehicle.corner;
  checkRange(g, "vehicle.m_s", c.m_s, 1e-3, 1e5, "kg");
  checkRange(g, "vehicle.m_us", c.m_us, 1e-4, 1e4, "kg");
  checkRange(g, "vehicle.k_s", c.k_s, 1e-2, 1e9, "N/m");
  checkRange(g, "vehicle.k_t", c.k_t, 1e-2, 1e10, "N/m");
  const auto& d = g.vehicle.damper;
  checkRange(g, "damper.tau", d.tau, 1e-6, 10.0, "s");
  checkRange(g, "damper.c_nom", d.c_nom, 0.0, 1e8, "N.s/m");
  checkRange(g, "damper.k_nom", d.k_nom, 0.0, 1e9, "N/m");
  checkRange(g, "damper.beta1", d.beta1, 0.0, 1e8, "N");
  checkRange(g, "damper.beta2", d.beta2, 1e-2, 10.0, "");
  checkRange(g, "road_model.parameter", g.road_parameter, 1e-6, 1e5, "rad/s");
  checkRange(g, "discrete.sample_time", g.sample_time, 1e-6, 1.0, "s");
  checkRange(g, "design.rho_max", g.rho_max, 1e-9, 1e8, "N");
  // Appended piece by piece: GCC 12 gives a false -Wrestrict on "literal" + std::string&&.
  if (!(g.rho_eps < g.rho_max)) {
    fail(g, "design.rho_eps", std::string("(").append(numberText(g.rho_eps)).append(" N) must be below rho_max (")
                                  .append(numberText(g.rho_max)).append(" N)"));
  }
  if (g.rho_max > d.force_max * (1.0 + 1e-12)) {
    fail(g, "design.rho_max", std::string("(").append(numberText(g.rho_max)).append(" N) exceeds the damper's force_max (")
                                  .append(numberText(d.force_max)).append(" N)"));
  }
}

void checkGrid(const GainsFile& g) {
  const std::vector<double>& grid = g.rho_grid;
  const double tolerance = 1e-9 * g.rho_max;
  if (std::abs(grid.front() + g.rho_max) > tolerance || std::abs(grid.back() - g.rho_max) > tolerance) {
    fail(g, "discrete.rho_grid", "must run from -rho_max to rho_max (" + numberText(-g.rho_max) + " to " + numberText(g.rho_max) +
                                     " N), got " + numberText(grid.front()) + " to " + numberText(grid.back()) + " N");
  }
  const bool banded = g.schedulingKind() == Scheduling::kBanded;
  bool lower_edge = false, upper_edge = false;  // -rho_eps and +rho_eps repeated (banded)
  for (std::size_t i = 1; i < grid.size(); ++i) {
    if (grid[i] > grid[i - 1]) continue;
    const bool edge = banded && grid[i] == grid[i - 1] && std::abs(std::abs(grid[i]) - g.rho_eps) <= tolerance &&
                      (i < 2 || grid[i - 2] < grid[i]);
    if (edge) {
      lower_edge = lower_edge || grid[i] <= 0.0;
      upper_edge = upper_edge || grid[i] >= 0.0;
      continue;
    }
    fail(g, "discrete.rho_grid", "entry " + std::to_string(i + 1) + " (" + numberText(grid[i]) + " N) must be above entry " +
                                     std::to_string(i) + " (" + numberText(grid[i - 1]) + " N): the grid is ascending and its values " +
                                     "distinct, but for the band edges +-rho_eps of a banded design, which appear twice");
  }
  // The banded schedule's three segments (the run-time observer needs each): [-rho_max, -rho_eps], the frozen
  // band [-rho_eps, rho_eps], [rho_eps, rho_max], so both band edges appear twice (found by the gains fuzzer:
  // a grid without them passed, and the observer refused it with an internal error).
  if (banded && !(lower_edge && upper_edge)) {
    std::ostringstream what;
    what << "of a banded design must hold each band edge, -rho_eps and +rho_eps (" << numberText(g.rho_eps)
         << " N), twice: the ends of the frozen band's segment and of the segment beside it; it repeats "
         << (lower_edge ? "only -rho_eps" : (upper_edge ? "only +rho_eps" : "neither"));
    fail(g, "discrete.rho_grid", what.str());
  }
  const std::vector<double>& v = g.vertex_rho;
  if (!(v[0] < v[1]) || v[0] < -g.rho_max - tolerance || v[1] > g.rho_max + tolerance) {
    fail(g, "gains.vertex_rho", "is [" + numberText(v[0]) + ", " + numberText(v[1]) + "] N; the two design points must be distinct, " +
                                    "ascending and within [-rho_max, rho_max] = [" + numberText(-g.rho_max) + ", " + numberText(g.rho_max) + "] N");
  }
}

bool isUnitVector(const Eigen::VectorXd& v, Eigen::Index at) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::abs(v(i) - (i == at ? 1.0 : 0.0)) > 1e-12) return false;
  }
  return true;
}

// Spectral radius of Phi, the alpha mode left out where the design holds alpha (see gains_checks.h).
double radiusOfMovingModes(const Eigen::MatrixXd& phi, Eigen::Index alpha) {
  Eigen::MatrixXd M = phi;
  if (isUnitVector(phi.row(alpha).transpose(), alpha) || isUnitVector(phi.col(alpha), alpha)) {
    const Eigen::Index n = phi.rows();
    Eigen::MatrixXd reduced(n - 1, n - 1);
    for (Eigen::Index i = 0, r = 0; i < n; ++i) {
      if (i == alpha) continue;
      for (Eigen::Index j = 0, s = 0; j < n; ++j) {
        if (j == alpha) continue;
        reduced(r, s++) = phi(i, j);
      }
      ++r;
    }
    M = reduced;
  }
  return M.eigenvalues().cwiseAbs().maxCoeff();
}

void checkStability(const GainsFile& g) {
  for (std::size_t k = 0; k < g.phi.size(); ++k) {
    const double radius = radiusOfMovingModes(g.phi[k], g.alpha_index);
    if (radius < 1.0) continue;
    fail(g, "discrete.phi", "entry " + std::to_string(k + 1) + " (rho = " + numberText(g.rho_grid[k]) +
                                " N) is not a stable observer: spectral radius " + numberText(radius) +
                                " >= 1, alpha_hat would diverge");
  }
}

void compare(const GainsFile& g, const std::string& key, const Eigen::MatrixXd& in_file, const Eigen::MatrixXd& rebuilt,
             const std::string& from) {
  const double scale = std::max(1.0, rebuilt.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < rebuilt.rows(); ++i) {
    for (Eigen::Index j = 0; j < rebuilt.cols(); ++j) {
      if (std::abs(in_file(i, j) - rebuilt(i, j)) <= 1e-9 * scale) continue;
      fail(g, key, "row " + std::to_string(i + 1) + ", column " + std::to_string(j + 1) + " is " + numberText(in_file(i, j)) +
                       ", but the model rebuilt from " + from + " has " + numberText(rebuilt(i, j)) +
                       ": the matrices were not made for the vehicle this file names (edited, or from another file)");
    }
  }
}

void checkModel(const GainsFile& g) {
  const Eigen::Index n = g.A0.rows();
  const Eigen::Index road_states = n - 5;
  Eigen::MatrixXd A_mw(road_states, road_states);
  Eigen::RowVectorXd height = Eigen::RowVectorXd::Zero(road_states);
  height(0) = 1.0;
  const RoadKind kind = g.road_model;
  if (kind == RoadKind::kSine && road_states == 2) {
    A_mw << 0.0, 1.0, -g.road_parameter * g.road_parameter, 0.0;
  } else if (kind == RoadKind::kFirstOrder && road_states == 1) {
    A_mw(0, 0) = -g.road_parameter;
  } else {
    std::ostringstream what;  // a stream: GCC 12 warns falsely (-Wrestrict, -Wstringop-overread) on the chain
    what << "is \"" << toName(kind) << "\", which does not fit a model of " << n << " states (a sine road has 7, a first-order road 6)";
    fail(g, "road_model.kind", what.str());
  }
  const vehicle::QuarterCarMatrices q = vehicle::linearQuarterCarMatrices(g.vehicle.corner);
  const Eigen::Index alpha = g.alpha_index;
  Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(n, n), A1 = Eigen::MatrixXd::Zero(n, n);
  A0.topLeftCorner(4, 4) = q.A;
  A0.block(0, 5, 4, road_states) = q.B1 * height;
  A0.bottomRightCorner(road_states, road_states) = A_mw;
  A1.block(0, alpha, 4, 1) = q.B2;
  Eigen::MatrixXd C0 = Eigen::MatrixXd::Zero(2, n), C1 = Eigen::MatrixXd::Zero(2, n);
  C0.leftCols(4) = q.C;
  C1.col(alpha) = q.D2;
  Eigen::MatrixXd B_w = Eigen::MatrixXd::Zero(n, 1);
  B_w.topRows(4) = q.B1;
  const std::string vehicle = "[vehicle] and [road_model]";
  compare(g, "model.A0", g.A0, A0, vehicle);
  compare(g, "model.A1", g.A1, A1, "[vehicle]");
  compare(g, "model.C0", g.C0, C0, "[vehicle]");
  compare(g, "model.C1", g.C1, C1, "[vehicle]");
  compare(g, "model.B_w", g.B_w, B_w, "[vehicle]");
  // The noise channels: [nu_road per road state; nu_z_def; nu_zs_ddot; nu_force] (lpv/augmented_model.h).
  if (g.B_nu.cols() != road_states + 3) {
    fail(g, "model.B_nu", "has " + std::to_string(g.B_nu.cols()) + " columns; a model of " + std::to_string(n) + " states has " +
                              std::to_string(road_states + 3) + " noise inputs");
  }
  Eigen::MatrixXd B_nu = Eigen::MatrixXd::Zero(n, road_states + 3), D_nu = Eigen::MatrixXd::Zero(2, road_states + 3);
  B_nu.block(5, 0, road_states, road_states) = g.noise_road * Eigen::MatrixXd::Identity(road_states, road_states);
  B_nu.block(0, road_states + 2, 4, 1) = g.noise_force * q.B2;
  D_nu(0, road_states) = g.noise_z_def;
  D_nu(1, road_states + 1) = g.noise_zs_ddot;
  D_nu.block(0, road_states + 2, 2, 1) = g.noise_force * q.D2;
  compare(g, "model.B_nu", g.B_nu, B_nu, "[noise] and [vehicle]");
  compare(g, "model.D_nu", g.D_nu, D_nu, "[noise] and [vehicle]");
}

}  // namespace

void checkGainsPlausible(const GainsFile& g) {
  for (const auto& [key, M] : {std::pair<const char*, const Eigen::MatrixXd*>{"model.A0", &g.A0}, {"model.A1", &g.A1},
                               {"model.C0", &g.C0}, {"model.C1", &g.C1}, {"model.B_w", &g.B_w}, {"model.B_nu", &g.B_nu},
                               {"model.D_nu", &g.D_nu}}) {
    checkEntries(g, key, *M);
  }
  checkList(g, "gains.vertex_gain", g.vertex_gain);
  checkList(g, "discrete.phi", g.phi);
  checkList(g, "discrete.gamma", g.gamma);
  checkList(g, "discrete.gamma_ramp", g.gamma_ramp);
  const Eigen::Map<const Eigen::VectorXd> grid(g.rho_grid.data(), static_cast<Eigen::Index>(g.rho_grid.size()));
  checkEntries(g, "discrete.rho_grid", grid);
  const Eigen::Map<const Eigen::VectorXd> vertices(g.vertex_rho.data(), static_cast<Eigen::Index>(g.vertex_rho.size()));
  checkEntries(g, "gains.vertex_rho", vertices);
  checkPhysical(g);
  checkGrid(g);
  checkModel(g);
  checkStability(g);
}

}  // namespace lpvfe::io
