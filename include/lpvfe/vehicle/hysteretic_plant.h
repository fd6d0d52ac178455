#pragma once
// The quarter-car and the full vehicle with Bouc-Wen hysteretic dampers (vehicle/hysteretic_damper.h)
// instead of the ER damper of the estimators' model: plants that break the model on purpose
// (docs/vehicle-models.md, "Plants that differ from the model").
//
// Each model's state is the ER model's state followed by one Bouc-Wen state z per damper:
//   HystereticQuarterCar    [z_s, z_s', z_us, z_us', F_ER, z]                        (6)
//   HystereticFullVehicle   [FullVehicle state (18), z[4] in corner order]           (22)
// The mechanics given the damper force states are exactly the ER model's (the body and wheel equations
// see only F_ER): the derivative takes the ER model's derivative and replaces each damper force row with the
// hysteretic force law, and appends the z rates. Outputs are the ER model's outputs of the leading state.
// Start at z = 0 (no yielded history) with the rest of the state at rest, as the ER models do.
#include <array>

#include <Eigen/Dense>

#include "lpvfe/vehicle/full_vehicle.h"
#include "lpvfe/vehicle/hysteretic_damper.h"
#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::vehicle {

class HystereticQuarterCar {
 public:
  static constexpr int kStateCount = QuarterCar::kStateCount + 1;
  static constexpr int kHysteresisState = QuarterCar::kStateCount;  // index of z
  using State = Eigen::Matrix<double, kStateCount, 1>;

  HystereticQuarterCar(const VehicleParameters& vehicle, bool nonlinear_terms, const HysteresisParameters& hysteresis);

  State derivative(const State& x, const CornerInputs& input) const;
  CornerOutputs outputs(const State& x, const CornerInputs& input) const;
  const QuarterCar& mechanics() const { return mechanics_; }
  const HystereticDamper& damper() const { return damper_; }

 private:
  QuarterCar mechanics_;
  HystereticDamper damper_;
};

class HystereticFullVehicle {
 public:
  static constexpr int kStateCount = FullVehicle::kStateCount + kCornerCount;
  static constexpr int kHysteresisState = FullVehicle::kStateCount;  // index of z of the front-left corner
  using State = Eigen::Matrix<double, kStateCount, 1>;

  HystereticFullVehicle(const FullVehicleParameters& parameters, const HysteresisParameters& hysteresis);

  State derivative(const State& x, const FullVehicleInputs& input) const;
  std::array<CornerOutputs, kCornerCount> outputs(const State& x, const FullVehicleInputs& input) const;
  const FullVehicle& mechanics() const { return mechanics_; }
  const HystereticDamper& damper(int corner) const { return dampers_[static_cast<size_t>(corner)]; }

 private:
  FullVehicle mechanics_;
  std::array<HystereticDamper, kCornerCount> dampers_;
};

}  // namespace lpvfe::vehicle
