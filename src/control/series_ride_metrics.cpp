// Ride metrics of a run's time series. See series_ride_metrics.h.
#include "lpvfe/control/series_ride_metrics.h"

#include <cmath>

#include <Eigen/Dense>

#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::control {
namespace {

double sampleTime(const std::vector<double>& t) {
  return t.size() >= 2 ? (t.back() - t.front()) / static_cast<double>(t.size() - 1) : 1e-3;
}

}  // namespace

std::vector<double> reconstructedTyreForce(const io::TimeSeries& series, const std::string& suffix,
                                           const vehicle::VehicleParameters& corner) {
  const std::vector<double>& t = series.column("t");
  const std::vector<double>& zs_ddot = series.column("zs_ddot_true" + suffix);
  const std::vector<double>& z_def = series.column("z_def_true" + suffix);
  const std::vector<double>& z_def_dot = series.column("z_def_dot_true" + suffix);
  const std::vector<double>& f_er = series.column("F_ER_healthy" + suffix);
  const std::vector<double>& alpha = series.column("alpha" + suffix);
  const std::size_t n = t.size();
  std::vector<double> force(n, 0.0);
  if (n < 3) return force;
  const double dt = sampleTime(t);
  for (std::size_t k = 0; k < n; ++k) {
    double z_def_ddot = 0.0;
    if (k == 0) {
      z_def_ddot = (z_def_dot[1] - z_def_dot[0]) / dt;
    } else if (k + 1 == n) {
      z_def_ddot = (z_def_dot[k] - z_def_dot[k - 1]) / dt;
    } else {
      z_def_ddot = (z_def_dot[k + 1] - z_def_dot[k - 1]) / (2.0 * dt);
    }
    const double zus_ddot = zs_ddot[k] - z_def_ddot;
    force[k] = corner.corner.m_us * zus_ddot - vehicle::springForce(corner, z_def[k]) - alpha[k] * f_er[k];
  }
  return force;
}

RideMetrics cornerRideMetrics(const io::TimeSeries& series, const std::string& suffix, const vehicle::VehicleParameters& corner,
                              const SeriesRideOptions& options) {
  const std::vector<double>& t = series.column("t");
  const std::vector<double> tyre = reconstructedTyreForce(series, suffix, corner);
  const std::vector<double>& zs_ddot = series.column("zs_ddot_true" + suffix);
  const std::vector<double>& z_def = series.column("z_def_true" + suffix);
  const std::vector<double>& z_def_dot = series.column("z_def_dot_true" + suffix);
  const std::vector<double>& f_er = series.column("F_ER_healthy" + suffix);
  const std::vector<double>& alpha = series.column("alpha" + suffix);
  RideMetricsOptions metric_options;
  metric_options.sample_time = sampleTime(t);
  metric_options.static_tyre_load = (corner.corner.m_s + corner.corner.m_us) * vehicle::kGravity;
  metric_options.travel_limit = options.travel_limit;
  metric_options.window_start = options.window_start;
  metric_options.window_end = options.window_end;
  RideMetricsAccumulator metrics(metric_options);
  for (std::size_t k = 0; k < t.size(); ++k) {
    metrics.add(RideSample{t[k], zs_ddot[k], tyre[k], z_def[k], z_def_dot[k], alpha[k] * f_er[k]});
  }
  return metrics.finish();
}

std::array<std::vector<double>, 3> bodyAccelerations(const io::TimeSeries& series, const vehicle::FullVehicle& car) {
  Eigen::Matrix<double, vehicle::kCornerCount, 3> kinematics;
  std::array<const std::vector<double>*, vehicle::kCornerCount> corner_acceleration{};
  for (int i = 0; i < vehicle::kCornerCount; ++i) {
    kinematics.row(i) << 1.0, car.cornerX(i), -car.cornerY(i);
    corner_acceleration[static_cast<std::size_t>(i)] =
        &series.column(std::string("zs_ddot_true") + sim::kCornerSuffixes[static_cast<std::size_t>(i)]);
  }
  // Least squares: (K^T K)^-1 K^T, once.
  const Eigen::Matrix<double, 3, vehicle::kCornerCount> fit =
      (kinematics.transpose() * kinematics).ldlt().solve(kinematics.transpose());
  const std::size_t n = series.rows();
  std::array<std::vector<double>, 3> body;
  for (auto& b : body) b.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Matrix<double, vehicle::kCornerCount, 1> a;
    for (std::size_t i = 0; i < corner_acceleration.size(); ++i) a(static_cast<Eigen::Index>(i)) = (*corner_acceleration[i])[k];
    const Eigen::Vector3d q = fit * a;
    for (std::size_t j = 0; j < 3; ++j) body[j][k] = q(static_cast<Eigen::Index>(j));
  }
  return body;
}

BodyRideMetrics bodyRideMetrics(const io::TimeSeries& series, const vehicle::FullVehicle& car, const SeriesRideOptions& options) {
  const std::vector<double>& t = series.column("t");
  const std::array<std::vector<double>, 3> body = bodyAccelerations(series, car);
  const double dt = sampleTime(t);
  WkFilter wk(dt);
  double sum_aw2 = 0.0, sum_aw4 = 0.0, sum_h2 = 0.0, sum_p2 = 0.0, sum_r2 = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double a_w = wk.step(body[0][k]);
    if (!(t[k] >= options.window_start && t[k] <= options.window_end)) continue;
    ++count;
    sum_aw2 += a_w * a_w;
    sum_aw4 += a_w * a_w * a_w * a_w;
    sum_h2 += body[0][k] * body[0][k];
    sum_p2 += body[1][k] * body[1][k];
    sum_r2 += body[2][k] * body[2][k];
  }
  BodyRideMetrics m;
  if (count == 0) return m;
  const double n = static_cast<double>(count);
  m.wk_rms = std::sqrt(sum_aw2 / n);
  m.vdv = std::pow(sum_aw4 * dt, 0.25);
  m.heave_rms = std::sqrt(sum_h2 / n);
  m.pitch_rms = std::sqrt(sum_p2 / n);
  m.roll_rms = std::sqrt(sum_r2 / n);
  return m;
}

}  // namespace lpvfe::control
