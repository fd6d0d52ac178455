// The closed loop on the full vehicle. See full_vehicle_closed_loop.h.
#include "lpvfe/control/full_vehicle_closed_loop.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

#include <Eigen/Dense>

#include "lpvfe/control/wrench_allocation.h"
#include "lpvfe/error.h"
#include "lpvfe/estimation/coupled_corner_observers.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/corner_forces.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/vehicle/full_vehicle.h"
#include "lpvfe/vehicle/road.h"
#include "lpvfe/vehicle/sensors.h"

namespace lpvfe::control {

FullVehicleClosedLoopResult runFullVehicleClosedLoop(const FullVehicleClosedLoopSpec& spec, const io::GainsFile& gains) {
  const sim::Scenario& scenario = spec.scenario;
  if (scenario.plant != sim::PlantModel::kFullVehicle) {
    throw InputError(scenario.source + ": the full-vehicle closed loop takes model = \"full-vehicle\"");
  }
  if (std::abs(gains.sample_time - scenario.dt) > 1e-12 * scenario.dt) {
    std::ostringstream message;
    message << scenario.source << ": dt = " << scenario.dt << " s differs from the gains file's sample time " << gains.sample_time << " s";
    throw InputError(message.str());
  }
  const vehicle::FullVehicleParameters model_car = io::loadFullVehicle(scenario.vehicle);
  vehicle::FullVehicleParameters plant_car = model_car;
  for (vehicle::VehicleParameters& corner : plant_car.corners) corner.damper = sim::plantDamper(corner.damper, scenario.plant_damper);
  const vehicle::FullVehicle plant(plant_car);
  const double span = scenario.duration + vehicle::largestCornerDelay(scenario.road, model_car.wheelbase);
  const std::unique_ptr<vehicle::RoadProfile> road = vehicle::makeRoad(scenario.road, span);
  const std::array<vehicle::TrackInput, 4> tracks = vehicle::cornerInputs(*road, scenario.road, model_car.wheelbase);

  AllocationGeometry geometry;
  std::vector<vehicle::FaultProfile> faults;
  std::vector<vehicle::SensorModel> sensors;
  // The paper's Remark 4 with the pitch/roll coupling taken out of each corner's acceleration: four
  // independent quarter-car observers read alpha 0.84 on a healthy corner of this car (measured).
  estimation::CoupledCornerObservers observers(gains, model_car, true, spec.observer);
  std::vector<estimation::FaultVerdict> verdicts;
  std::vector<SemiActiveController> controllers;
  std::vector<vehicle::ErDamper> dampers;
  std::vector<RideMetricsAccumulator> metrics;
  for (std::size_t i = 0; i < 4; ++i) {
    geometry.x[i] = plant.cornerX(static_cast<int>(i));
    geometry.y[i] = plant.cornerY(static_cast<int>(i));
    faults.emplace_back(i < scenario.corner_faults.size() ? scenario.corner_faults[i] : scenario.fault);
    sensors.emplace_back(scenario.sensors, i);
    verdicts.emplace_back(spec.verdict, scenario.dt);
    const vehicle::VehicleParameters& corner = model_car.corners[i];
    controllers.emplace_back(spec.controller, corner.damper, scenario.dt, scenario.source + " [control]");
    dampers.emplace_back(corner.damper);
    RideMetricsOptions o;
    o.sample_time = scenario.dt;
    o.static_tyre_load = (corner.corner.m_s + corner.corner.m_us) * vehicle::kGravity;
    o.travel_limit = spec.controller.travel_limit;
    o.window_start = scenario.metrics_window[0];
    o.window_end = scenario.metrics_window[1];
    metrics.emplace_back(o);
  }
  // The body's heave, pitch, roll accelerations from the corners' (least squares, series_ride_metrics.h).
  Eigen::Matrix<double, 4, 3> kinematics;
  for (std::size_t i = 0; i < 4; ++i) kinematics.row(static_cast<Eigen::Index>(i)) << 1.0, geometry.x[i], -geometry.y[i];
  const Eigen::Matrix<double, 3, 4> fit = (kinematics.transpose() * kinematics).ldlt().solve(kinematics.transpose());
  WkFilter body_wk(scenario.dt);
  double sum_aw2 = 0.0, sum_aw4 = 0.0, sum_h2 = 0.0, sum_p2 = 0.0, sum_r2 = 0.0;

  const auto n = static_cast<std::size_t>(std::llround(scenario.duration / scenario.dt)) + 1;
  const double tail_start = scenario.metrics_window[1] - (scenario.metrics_window[1] - scenario.metrics_window[0]) / 5.0;
  FullVehicleClosedLoopResult result;
  std::array<double, 4> alpha_hat{1.0, 1.0, 1.0, 1.0}, tail_sum{};
  std::array<estimation::Verdict, 4> current{};
  current.fill(estimation::Verdict::kNotExcited);
  std::size_t window_count = 0, tail_count = 0, allocated_count = 0;
  // The recorded columns, per corner in the plant series' order, then the controller's.
  static constexpr std::array<const char*, 13> kColumns = {"z_def", "zs_ddot", "d_c", "F_ER", "F_ER_healthy", "alpha",
                                                           "z_def_true", "z_def_dot_true", "zs_ddot_true", "z_r",
                                                           "u_request", "alpha_hat_control", "alpha_used"};
  std::vector<double> time;
  std::array<std::array<std::vector<double>, kColumns.size()>, 4> columns;
  if (spec.record) {
    time.reserve(n);
    for (auto& corner : columns) {
      for (auto& c : corner) c.reserve(n);
    }
  }
  using State = vehicle::FullVehicle::State;
  State x = State::Zero();
  const double soft = spec.controller.soft_duty, hard = spec.controller.hard_duty;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * scenario.dt;
    vehicle::FullVehicleInputs held;
    for (std::size_t i = 0; i < 4; ++i) {
      held.z_r[i] = tracks[i].heightAt(t);
      held.alpha[i] = faults[i].alpha(t);
    }
    const auto truth = plant.outputs(x, held);
    std::array<vehicle::Measurement, 4> measured{};
    std::array<ControlOutput, 4> command{};
    bool weak = false;
    for (std::size_t i = 0; i < 4; ++i) {
      measured[i] = sensors[i].measure(truth[i].z_def, truth[i].zs_ddot);
      command[i] = controllers[i].step(ControlInput{measured[i].z_def, measured[i].zs_ddot, alpha_hat[i] + spec.alpha_offset[i], current[i]});
      held.d_c[i] = command[i].d_c;
      if (command[i].alpha_used < 1.0) weak = true;
    }
    const bool allocate = spec.controller.fault_tolerant && spec.redistribute && weak;
    if (allocate) {
      CornerArray preferred{}, lo{}, hi{};
      for (std::size_t i = 0; i < 4; ++i) {
        const double z = measured[i].z_def, v = command[i].z_def_dot;
        // What the healthy damper would deliver under the law: its static force at the nominal duty.
        const DutyCommand nominal = dutyForRequest(dampers[i], command[i].request, z, v, 1.0, soft, hard);
        preferred[i] = -nominal.achievable;
        const ForceRange range = deliverableRange(dampers[i].saturatedStaticForce(z, v, soft),
                                                  dampers[i].saturatedStaticForce(z, v, hard), command[i].alpha_used);
        lo[i] = range.lo;
        hi[i] = range.hi;
      }
      const AllocationResult allocation = allocateWrench(bodyWrench(geometry, preferred), preferred, lo, hi, geometry);
      for (std::size_t i = 0; i < 4; ++i) {
        held.d_c[i] = dutyForRequest(dampers[i], -allocation.force[i], measured[i].z_def, command[i].z_def_dot,
                                     command[i].alpha_used, soft, hard).d_c;
      }
    }
    if (spec.record) {
      time.push_back(t);
      for (std::size_t i = 0; i < 4; ++i) {
        const double row[kColumns.size()] = {measured[i].z_def, measured[i].zs_ddot, held.d_c[i], truth[i].u_f, truth[i].f_er,
                                             held.alpha[i], truth[i].z_def, truth[i].z_def_dot, truth[i].zs_ddot, held.z_r[i],
                                             command[i].request, alpha_hat[i], command[i].alpha_used};
        for (std::size_t c = 0; c < kColumns.size(); ++c) columns[i][c].push_back(row[c]);
      }
    }
    std::array<estimation::SensorSample, 4> samples{};
    for (std::size_t i = 0; i < 4; ++i) samples[i] = {measured[i].z_def, measured[i].zs_ddot, held.d_c[i]};
    const std::array<estimation::EstimatorOutput, 4> estimates = observers.step(samples);
    for (std::size_t i = 0; i < 4; ++i) {
      alpha_hat[i] = estimates[i].alpha_hat;
      current[i] = verdicts[i].step(estimates[i].alpha_hat, estimates[i].alpha_updating).verdict;
      metrics[i].add(RideSample{t, truth[i].zs_ddot, truth[i].tyre_force, truth[i].z_def, truth[i].z_def_dot, truth[i].u_f});
    }
    const Eigen::Vector4d corner_a(truth[0].zs_ddot, truth[1].zs_ddot, truth[2].zs_ddot, truth[3].zs_ddot);
    const Eigen::Vector3d body = fit * corner_a;
    const double a_w = body_wk.step(body(0));
    if (t >= scenario.metrics_window[0] && t <= scenario.metrics_window[1]) {
      ++window_count;
      if (allocate) ++allocated_count;
      sum_aw2 += a_w * a_w;
      sum_aw4 += a_w * a_w * a_w * a_w;
      sum_h2 += body(0) * body(0);
      sum_p2 += body(1) * body(1);
      sum_r2 += body(2) * body(2);
      if (t >= tail_start) {
        ++tail_count;
        for (std::size_t i = 0; i < 4; ++i) tail_sum[i] += alpha_hat[i];
      }
    }
    result.max_abs_state = std::max(result.max_abs_state, std::abs(x(0)));
    for (int i = 0; i < 4; ++i) result.max_abs_state = std::max(result.max_abs_state, std::abs(x(6 + i)));
    if (!x.allFinite()) {
      result.finite = false;
      break;
    }
    auto inputs_at = [&](double tau) {
      vehicle::FullVehicleInputs now = held;
      for (std::size_t i = 0; i < 4; ++i) now.z_r[i] = tracks[i].heightAt(tau);
      return now;
    };
    if (k + 1 < n) vehicle::advancePlant(plant, x, t, scenario.dt, inputs_at, spec.integration);
  }
  if (spec.record) {
    result.series.source = scenario.source;
    result.series.add("t", std::move(time));
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t c = 0; c < kColumns.size(); ++c) {
        result.series.add(std::string(kColumns[c]) + sim::kCornerSuffixes[i], std::move(columns[i][c]));
      }
    }
  }
  for (std::size_t i = 0; i < 4; ++i) {
    result.corners[i] = metrics[i].finish();
    if (tail_count > 0) result.alpha_hat_end[i] = tail_sum[i] / static_cast<double>(tail_count);
  }
  if (window_count > 0) {
    const double m = static_cast<double>(window_count);
    result.body = {std::sqrt(sum_aw2 / m), std::pow(sum_aw4 * scenario.dt, 0.25), std::sqrt(sum_h2 / m), std::sqrt(sum_p2 / m),
                   std::sqrt(sum_r2 / m)};
    result.allocated_share = static_cast<double>(allocated_count) / m;
  }
  return result;
}

}  // namespace lpvfe::control
