#pragma once
// The augmented (extended-state) LPV fault model of eq (21), in the reading of docs/paper-notes.md section 2:
//
//   x_a = [x; alpha; w_m],  x = [z_s, z_s', z_us, z_us'],  w_m = the road model's state (z_r = h w_m)
//   x_a' = A_a(rho) x_a + B_w dw + B_nu nu,     A_a(rho) = A0 + rho A1
//   y    = C_a(rho) x_a + D_w dw + D_nu nu,     C_a(rho) = C0 + rho C1,     y = [z_def, z_s'']
//   e_alpha = E x_a picks alpha.
//
// rho = F_ER (N) is the healthy damper force the online damper model computes. The alpha column is B2 rho
// in the x rows and D2 rho in the outputs; the alpha row is zero (alpha' = 0). The road model's height
// drives the quarter-car through B1 h; its own dynamics are A_mw. The unknown road error dw (m) enters like
// z_r (B_w = [B1; 0; 0], D_w = 0). The noise nu = [nu_road; nu_y] is unit-intensity white noise shaped by
// the design weights of NoiseWeights: it drives the road-model rows and the outputs.
//
// Symmetry (docs/paper-notes.md 4.1): with T = diag(I4, -1, I), A_a(-rho) = T A_a(rho) T and C_a(-rho) = C_a(rho) T
// (T = T^-1), so a gain L designed for rho > 0 gives L(-rho) = T L(rho) for rho < 0.
#include <Eigen/Dense>
#include <string>

#include "lpvfe/io/design_choices.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::lpv {

// Known road model w_m' = A_mw w_m (+ noise), z_r = height w_m.
struct RoadModel {
  io::RoadKind kind = io::RoadKind::kSine;  // its name, io::toName(kind), is the gains file's road_model.kind
  Eigen::MatrixXd A_mw;
  Eigen::RowVectorXd height;  // z_r = height * w_m
};

// Sinusoidal bumps of angular frequency omega (rad/s): w_m = [z_r, z_r'], A_mw = [[0, 1], [-omega^2, 0]].
RoadModel sineRoadModel(double omega);
// A slowly varying road height (random walk filtered at `corner` rad/s): w_m = [z_r], A_mw = [-corner]. For
// ISO 8608 roads, whose displacement PSD falls as n^-2 (an integrated white noise), corner ~ 2 pi 0.01 speed.
RoadModel firstOrderRoadModel(double corner);

// Design weights of the noise channels (the paper does not give B_nu and D_nu). Defaults are the noise
// levels of the shipped scenarios' sensors and a road model that is right to a fraction of a millimetre.
struct NoiseWeights {
  double z_def = 1e-4;        // m: deflection sensor noise
  double zs_ddot = 0.05;      // m/s^2: accelerometer noise
  double road_height = 1e-4;  // m/s per sqrt(Hz)-ish: process noise on each road-model state (per unit time)
  // N: white force noise where the damper force acts (B2, D2): the online damper model's error (a mis-timed
  // Coulomb sign, the rate filter's lag). Weighting it in the H2 objective lowers the alpha channel's
  // bandwidth to what the damper model's accuracy supports. Off by default: measured on the paper's
  // scenarios it does not lower alpha_hat's ripple (a force error and an alpha change look the same
  // instantly), while it inflates trace(N) thirty-fold (docs/estimation.md).
  double damper_force = 0.0;
};

struct AugmentedModel {
  Eigen::MatrixXd A0, A1, C0, C1;  // A_a(rho) = A0 + rho A1, C_a(rho) = C0 + rho C1
  Eigen::MatrixXd B_w, D_w;        // road error dw (m)
  Eigen::MatrixXd B_nu, D_nu;      // noise nu (unit white noise)
  Eigen::RowVectorXd E;            // e_alpha = E x_a
  Eigen::MatrixXd T;               // the symmetry diag(I4, -1, I)
  int alpha_index = 4;
  RoadModel road;
  vehicle::CornerParameters corner;
  NoiseWeights noise;

  int states() const { return static_cast<int>(A0.rows()); }
  Eigen::MatrixXd A(double rho) const { return A0 + rho * A1; }
  Eigen::MatrixXd C(double rho) const { return C0 + rho * C1; }
};

AugmentedModel buildAugmentedModel(const vehicle::CornerParameters& corner, const RoadModel& road,
                                   const NoiseWeights& noise = {});

}  // namespace lpvfe::lpv
