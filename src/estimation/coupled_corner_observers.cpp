#include "lpvfe/estimation/coupled_corner_observers.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "lpvfe/vehicle/full_vehicle.h"

namespace lpvfe::estimation {
namespace {

void requirePositive(const std::string& what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument("coupled corner observers: " + what + " = " + std::to_string(value) + " must be > 0");
  }
}

}  // namespace

CoupledCornerObservers::CoupledCornerObservers(const io::GainsFile& gains, const vehicle::FullVehicleParameters& body,
                                               bool compensate, const LpvObserverOptions& options)
    : observers_{LpvObserver(gains, options), LpvObserver(gains, options), LpvObserver(gains, options),
                 LpvObserver(gains, options)},
      compensate_(compensate) {
  const double mass = body.sprung_mass();
  requirePositive("sprung mass (kg)", mass);
  requirePositive("inertia_pitch (kg m^2)", body.inertia_pitch);
  requirePositive("inertia_roll (kg m^2)", body.inertia_roll);
  const vehicle::FullVehicle geometry(body);  // the plant's own corner positions
  for (std::size_t i = 0; i < kCorners; ++i) {
    for (std::size_t j = 0; j < kCorners; ++j) {
      coupling_[i][j] = 1.0 / mass + geometry.cornerX(static_cast<int>(i)) * geometry.cornerX(static_cast<int>(j)) / body.inertia_pitch +
                       geometry.cornerY(static_cast<int>(i)) * geometry.cornerY(static_cast<int>(j)) / body.inertia_roll;
    }
    requirePositive(std::string(vehicle::kCornerNames[i]) + " m_s (kg)", body.corners[i].corner.m_s);
    equivalent_mass_[i] = body.corners[i].corner.m_s * coupling_[i][i];
  }
}

void CoupledCornerObservers::reset() {
  for (auto& observer : observers_) observer.reset();
}

std::array<EstimatorOutput, CoupledCornerObservers::kCorners> CoupledCornerObservers::step(
    const std::array<SensorSample, kCorners>& raw) {
  std::array<double, kCorners> acceleration{};
  for (std::size_t j = 0; j < kCorners; ++j) {
    acceleration[j] = observers_[j].prepare(raw[j]).zs_ddot;
    force_[j] = observers_[j].estimatedBodyForce();
  }
  std::array<EstimatorOutput, kCorners> out;
  for (std::size_t i = 0; i < kCorners; ++i) out[i] = observers_[i].finish(quarterCarAcceleration(i, acceleration, force_));
  return out;
}

double CoupledCornerObservers::quarterCarAcceleration(std::size_t i, const std::array<double, kCorners>& a,
                                                      const std::array<double, kCorners>& force) const {
  if (!compensate_) return a[i];
  double explained = a[i];
  for (std::size_t j = 0; j < kCorners; ++j) {
    if (j != i) explained -= coupling_[i][j] * force[j];
  }
  return explained / equivalent_mass_[i];
}

}  // namespace lpvfe::estimation
