// The closed-loop quarter-car run. See closed_loop_run.h.
#include "lpvfe/control/closed_loop_run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/corner_forces.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/vehicle/quarter_car.h"
#include "lpvfe/vehicle/road.h"
#include "lpvfe/vehicle/sensors.h"

namespace lpvfe::control {

double recoveredShare(double healthy, double faulty, double tolerant, double min_relative_degradation) {
  if (!(faulty - healthy > min_relative_degradation * std::abs(healthy))) return std::numeric_limits<double>::quiet_NaN();
  return (faulty - tolerant) / (faulty - healthy);
}

ClosedLoopSpec closedLoopSpec(const sim::Scenario& scenario) {
  if (!scenario.control) {
    throw InputError(scenario.source + ": has no [control] table, which a closed-loop run needs (docs/control.md)");
  }
  ClosedLoopSpec spec;
  spec.scenario = scenario;
  spec.controller = *scenario.control;
  return spec;
}

ClosedLoopResult runClosedLoop(const ClosedLoopSpec& spec, const io::GainsFile& gains) {
  const sim::Scenario& scenario = spec.scenario;
  if (scenario.plant == sim::PlantModel::kFullVehicle) {
    throw InputError(scenario.source + ": the closed-loop run takes a quarter-car plant (model = \"full-vehicle\" given)");
  }
  if (std::abs(gains.sample_time - scenario.dt) > 1e-12 * scenario.dt) {
    std::ostringstream message;
    message << scenario.source << ": dt = " << scenario.dt << " s differs from the gains file's sample time "
            << gains.sample_time << " s";
    throw InputError(message.str());
  }
  const vehicle::VehicleParameters model_vehicle = io::loadVehicle(scenario.vehicle);
  vehicle::VehicleParameters plant_vehicle = model_vehicle;
  plant_vehicle.damper = sim::plantDamper(model_vehicle.damper, scenario.plant_damper);
  const vehicle::QuarterCar plant(plant_vehicle, scenario.plant == sim::PlantModel::kQuarterCarNonlinear);
  const std::unique_ptr<vehicle::RoadProfile> road = vehicle::makeRoad(scenario.road, scenario.duration);
  const vehicle::FaultProfile fault(scenario.fault);
  vehicle::SensorModel sensors(scenario.sensors);
  estimation::LpvObserver observer(gains, spec.observer);
  estimation::FaultVerdict verdict(spec.verdict, scenario.dt);
  SemiActiveController controller(spec.controller, model_vehicle.damper, scenario.dt, scenario.source + " [control]");

  RideMetricsOptions metric_options;
  metric_options.sample_time = scenario.dt;
  metric_options.static_tyre_load = (model_vehicle.corner.m_s + model_vehicle.corner.m_us) * vehicle::kGravity;
  metric_options.travel_limit = spec.controller.travel_limit;
  metric_options.window_start = scenario.metrics_window[0];
  metric_options.window_end = scenario.metrics_window[1];
  RideMetricsAccumulator metrics(metric_options);

  const auto n = static_cast<std::size_t>(std::llround(scenario.duration / scenario.dt)) + 1;
  const double window_length = scenario.metrics_window[1] - scenario.metrics_window[0];
  const double tail_start = scenario.metrics_window[1] - window_length / 5.0;
  ClosedLoopResult result;
  double tail_sum = 0.0;
  std::size_t tail_count = 0, window_count = 0, tolerant_count = 0, saturated_count = 0;
  double alpha_hat = 1.0;
  estimation::Verdict current = estimation::Verdict::kNotExcited;
  using State = vehicle::QuarterCar::State;
  State x = State::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * scenario.dt;
    const double z_r = road->height(t), alpha = fault.alpha(t);
    const vehicle::CornerOutputs truth = plant.outputs(x, vehicle::CornerInputs{z_r, 0.0, alpha});
    const vehicle::Measurement measured = sensors.measure(truth.z_def, truth.zs_ddot);
    ControlInput input;
    input.z_def = measured.z_def;
    input.zs_ddot = measured.zs_ddot;
    input.alpha_hat = spec.alpha_override.value_or(alpha_hat) + spec.alpha_offset;
    input.verdict = spec.verdict_override.value_or(current);
    const ControlOutput command = controller.step(input);
    const estimation::EstimatorOutput estimate =
        observer.step(estimation::SensorSample{measured.z_def, measured.zs_ddot, command.d_c});
    alpha_hat = estimate.alpha_hat;
    current = verdict.step(estimate.alpha_hat, estimate.alpha_updating).verdict;
    metrics.add(RideSample{t, truth.zs_ddot, truth.tyre_force, truth.z_def, truth.z_def_dot, truth.u_f});
    if (t >= scenario.metrics_window[0] && t <= scenario.metrics_window[1]) {
      ++window_count;
      if (command.alpha_used < 1.0) ++tolerant_count;
      if (command.saturated) ++saturated_count;
      if (t >= tail_start) {
        tail_sum += alpha_hat;
        ++tail_count;
      }
    }
    if (spec.record) {
      ClosedLoopTraces& r = result.traces;
      r.t.push_back(t);
      r.d_c.push_back(command.d_c);
      r.request.push_back(command.request);
      r.z_def_dot_hat.push_back(command.z_def_dot);
      r.u_f.push_back(truth.u_f);
      r.z_def.push_back(truth.z_def);
      r.z_def_dot.push_back(truth.z_def_dot);
      r.zs_ddot.push_back(truth.zs_ddot);
      r.tyre_force.push_back(truth.tyre_force);
      r.alpha.push_back(alpha);
      r.alpha_hat.push_back(alpha_hat);
      r.alpha_used.push_back(command.alpha_used);
      r.verdict.push_back(static_cast<int>(current));
      r.z_def_measured.push_back(measured.z_def);
      r.zs_ddot_measured.push_back(measured.zs_ddot);
      r.f_er_healthy.push_back(truth.f_er);
      r.z_r.push_back(z_r);
    }
    result.max_abs_state = std::max({result.max_abs_state, std::abs(x(0)), std::abs(x(2))});
    if (!x.allFinite()) {
      result.finite = false;
      break;
    }
    const double duty = command.d_c;
    auto inputs_at = [&](double tau) { return vehicle::CornerInputs{road->height(tau), duty, alpha}; };
    if (k + 1 < n) vehicle::advancePlant(plant, x, t, scenario.dt, inputs_at, spec.integration);
  }
  result.metrics = metrics.finish();
  if (tail_count > 0) result.alpha_hat_end = tail_sum / static_cast<double>(tail_count);
  if (window_count > 0) {
    result.tolerant_share = static_cast<double>(tolerant_count) / static_cast<double>(window_count);
    result.saturated_share = static_cast<double>(saturated_count) / static_cast<double>(window_count);
  }
  return result;
}

}  // namespace lpvfe::control
