#pragma once
// The ride metrics (ride_metrics.h) of a run's time series (sim/plant_simulation.h columns), for the runs
// whose plant state is not at hand: every `lpvfe simulate` summary, open loop or closed loop.
//
// Per corner (columns with the corner's suffix): z_s'' = zs_ddot_true, z_def = z_def_true, z_def' =
// z_def_dot_true, the delivered force u_f = alpha F_ER_healthy (F_ER itself carries the force sensor's
// noise). The series has no tyre force; it is reconstructed from the wheel's equation of motion (Newton on
// the unsprung mass, the same for the quarter car and each corner of the full vehicle,
// vehicle/full_vehicle.h):
//   F_t = m_us z_us'' - F_s(z_def) - u_f,   z_us'' = z_s'' - z_def''
// with F_s the spring law (vehicle/corner_forces.h; linear k_s z_def for the linear quarter car) and z_def''
// the central difference of z_def' (one-sided at the ends). Its error is that of the difference,
// (omega dt)^2 / 6 of a component at omega: 1.2 % at the 42 Hz wheel hop at 1 kHz (tested against the
// plant's own tyre force of a closed-loop run). Static tyre load: (m_s + m_us) g of the corner.
//
// Body of a full vehicle: the heave, pitch and roll accelerations of the rigid body, the least-squares
// fit of the four corners' z_s,i'' = z'' + x_i theta'' - y_i phi'' (exact for the model, which uses these
// small-angle kinematics): W_k rms and VDV of the heave acceleration at the centre of gravity (ISO 2631-1
// vertical), its unweighted rms, and the unweighted rms of pitch and roll, rad/s^2.
// Units SI; windows as ride_metrics.h (the W_k filter runs from the first sample).
#include <array>
#include <string>

#include "lpvfe/control/ride_metrics.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/vehicle/full_vehicle.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::control {

struct SeriesRideOptions {
  double travel_limit = 0.02;  // m, > 0 (docs/control.md: a full car's +-100 mm at 1/5 scale)
  double window_start = 0.0;   // s
  double window_end = std::numeric_limits<double>::infinity();  // s
};

// The dynamic tyre force of one corner, N, per sample (see above). InputError naming the series' source
// and the column for a missing column; fewer than 3 samples give zeros.
std::vector<double> reconstructedTyreForce(const io::TimeSeries& series, const std::string& suffix,
                                           const vehicle::VehicleParameters& corner);

// One corner. `corner` must carry the plant's spring law (nonlinear terms removed for a linear plant).
RideMetrics cornerRideMetrics(const io::TimeSeries& series, const std::string& suffix, const vehicle::VehicleParameters& corner,
                              const SeriesRideOptions& options);

struct BodyRideMetrics {
  double wk_rms = 0.0;     // heave at the centre of gravity, W_k weighted, m/s^2
  double vdv = 0.0;        // m/s^1.75
  double heave_rms = 0.0;  // unweighted, m/s^2
  double pitch_rms = 0.0;  // rad/s^2
  double roll_rms = 0.0;   // rad/s^2
};

// The body's heave, pitch and roll accelerations per sample, fitted from the corners' zs_ddot_true_<suffix>
// columns (see above).
std::array<std::vector<double>, 3> bodyAccelerations(const io::TimeSeries& series, const vehicle::FullVehicle& car);

BodyRideMetrics bodyRideMetrics(const io::TimeSeries& series, const vehicle::FullVehicle& car, const SeriesRideOptions& options);

}  // namespace lpvfe::control
