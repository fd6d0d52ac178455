#pragma once
// Physical parameters of one suspension corner and of its electro-rheological (ER) damper.
//
// Units are SI throughout (m, m/s, N, N/m, N.s/m, s). The PWM duty cycle d_c is a fraction in [0, 1],
// not a percentage (see docs/conventions.md and the paper notes, section 1).
#include <optional>
#include <string>

namespace lpvfe::vehicle {

// Quarter-car (one corner) masses and stiffnesses: Table 1 of the paper for the Soben-car.
struct CornerParameters {
  double m_s = 2.27;       // sprung mass carried by this corner, kg
  double m_us = 0.25;      // unsprung (wheel + axle) mass, kg
  double k_s = 1396.80;    // suspension spring stiffness, N/m
  double k_t = 12269.81;   // tyre vertical stiffness, N/m
};

// ER damper force model of eqs (12)-(16): tau dF/dt + F = k_nom z_def + c_nom z_def_dot
//                                                         + beta1 d_c^beta2 sign(z_def_dot).
// Table 2 of the paper for the Soben-car.
struct DamperParameters {
  double k_nom = 47.2458;   // spring-like term, N/m
  double c_nom = 59.97;     // viscous term, N.s/m (Table 2 prints N.s/m^2: a typo)
  double tau = 0.020;       // first-order lag, s
  double beta1 = 35.8;      // controlled (yield) force at d_c = 1, N
  double beta2 = 1.0;       // exponent of d_c, dimensionless
  double force_max = 21.0;  // saturation |F_ER| <= force_max, N (eq 22)
  // When > 0, sign(v) is replaced by tanh(v / smooth_sign_velocity): a smooth sign, m/s.
  double smooth_sign_velocity = 0.0;
};

// Optional nonlinear spring: F_spring = k_s z_def + k_s3 z_def^3, plus bump stops that engage beyond
// +-bump_stop_gap with stiffness bump_stop_k. All zero means the linear spring.
struct SpringNonlinearity {
  double k_s3 = 0.0;           // cubic (progressive) stiffness, N/m^3
  double bump_stop_gap = 0.0;  // free deflection before the bump stop engages, m (0: no bump stop)
  double bump_stop_k = 0.0;    // bump-stop stiffness, N/m
  bool is_linear() const { return k_s3 == 0.0 && (bump_stop_gap <= 0.0 || bump_stop_k == 0.0); }
};

// One vehicle as read from a vehicle file (vehicles/*.toml).
struct VehicleParameters {
  std::string name = "soben-car";
  CornerParameters corner;
  DamperParameters damper;
  SpringNonlinearity spring;
  bool tyre_lift_off = false;  // true: the tyre force k_t (z_r - z_us) is clipped at 0 (it cannot pull)
};

}  // namespace lpvfe::vehicle
