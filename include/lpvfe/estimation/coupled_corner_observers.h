#pragma once
// Four quarter-car LPV observers on a full vehicle (the paper's Remark 4), with the pitch/roll coupling
// taken out of each corner's chassis acceleration (docs/paper-notes.md 4.8).
//
// A rigid body (mass M, pitch and roll inertias I_y, I_x about its centre of gravity) moved by the four
// suspension forces f_j (on the body, N) has, at the accelerometer above corner i (vehicle/full_vehicle.h),
//     a_i = sum_j H_ij f_j,     H_ij = 1/M + x_i x_j / I_y + y_i y_j / I_x   (1/kg),
// while corner i's quarter-car observer assumes a_i = f_i / m_i (m_i its sprung mass). Each step therefore
// feeds corner i the acceleration its quarter-car model explains,
//     a_i^qc = (a_i - sum_{j != i} H_ij f_j_hat) / (m_i H_ii),
// with f_j_hat = -F_s,j(z_def,j) - alpha_hat_j rho_j from corner j's own observer (its spring law, its
// damper model at the same aligned sample, and its alpha_hat of the previous step). With exact forces this
// is exactly f_i / m_i whatever the geometry (coupled_corner_observers_test.cpp). Without it the other
// corners' forces leak into a_i and bias alpha_hat_i by up to 0.14 on the paper-bench scenario (whose roll
// inertia I_x = 0.55 M (t/2)^2 couples left and right); with it the bias is below 0.011 (docs/estimation.md).
// (Even a symmetric body with I_y = M a b and I_x = M (t/2)^2, which behaves as four quarter-cars on a
// warp-free road, has H_ij != 0: H = (4/M)(I - warp projection); for exact forces the correction then gives
// what the raw acceleration already was.)
// What it assumes: the accelerometers sit above the suspension mounts; the geometry and inertias are
// known (a vehicle file's [full_vehicle] table). What it costs: the other corners' force errors (noise of
// z_def times k_s, the damper model's errors) enter through the off-diagonal H_ij (of the order of 1/M,
// against H_ii ~ 3.8/M on the Soben car).
#include <array>

#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/vehicle/full_vehicle_parameters.h"

namespace lpvfe::estimation {

class CoupledCornerObservers {
 public:
  static constexpr std::size_t kCorners = vehicle::kCornerCount;

  // One observer per corner (front-left, front-right, rear-left, rear-right), each built from `gains`
  // (a quarter-car design) with `options`; `body` gives the geometry, the inertias and each corner's
  // sprung mass (the springs are the observers' own, from the gains file). `compensate` false gives four
  // independent observers (Remark 4 as the paper has it). Throws std::invalid_argument for a non-positive
  // mass or inertia.
  CoupledCornerObservers(const io::GainsFile& gains, const vehicle::FullVehicleParameters& body, bool compensate = true,
                         const LpvObserverOptions& options = {});

  void reset();
  // Raw samples of the four corners at one instant in; the four outputs (of the aligned instant) out.
  std::array<EstimatorOutput, kCorners> step(const std::array<SensorSample, kCorners>& raw);

  // The acceleration corner i's quarter-car model explains, from the four measured accelerations `a`
  // (m/s^2) and the four estimated body forces `force` (N); the measured a_i itself when not compensating.
  double quarterCarAcceleration(std::size_t i, const std::array<double, kCorners>& a,
                                const std::array<double, kCorners>& force) const;
  // H (1/kg), row i = corner i's accelerometer.
  double coupling(int i, int j) const { return coupling_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]; }
  const LpvObserver& observer(int corner) const { return observers_[static_cast<std::size_t>(corner)]; }

 private:
  std::array<LpvObserver, kCorners> observers_;
  std::array<std::array<double, kCorners>, kCorners> coupling_{};
  std::array<double, kCorners> equivalent_mass_{};  // m_i H_ii
  std::array<double, kCorners> force_{};            // f_j_hat, N
  bool compensate_;
};

}  // namespace lpvfe::estimation
