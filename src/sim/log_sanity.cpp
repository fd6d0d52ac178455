#include "lpvfe/sim/log_sanity.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/estimation/online_damper_model.h"
#include "lpvfe/number_text.h"
#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::sim {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g
constexpr std::size_t kMinExcitedSamples = 500;

UnitFit fitUnits(const io::TimeSeries& log, const UnitCheckModel& model_of, const std::string& suffix, double zs_ddot_scale,
                 double z_def_scale, std::size_t rows, std::size_t& excited) {
  const vehicle::VehicleParameters& vehicle = model_of.vehicle;
  const auto& z_def = log.column("z_def" + suffix);
  const auto& zs_ddot = log.column("zs_ddot" + suffix);
  const auto& d_c = log.column("d_c" + suffix);
  const bool rate = log.has("z_def_dot" + suffix);
  const std::vector<double>* z_def_dot = rate ? &log.column("z_def_dot" + suffix) : nullptr;
  estimation::OnlineDamperModel model(vehicle.damper, estimation::RateOptions{}, model_of.sample_time);
  double force_rho = 0.0, rho_rho = 0.0, force_force = 0.0;
  std::vector<double> lhs, rho;
  for (std::size_t k = 0; k < rows; ++k) {
    estimation::SensorSample sample;
    sample.z_def = z_def_scale * z_def[k];
    sample.zs_ddot = zs_ddot_scale * zs_ddot[k];
    sample.d_c = std::clamp(d_c[k], 0.0, 1.0);
    if (rate) sample.z_def_dot = z_def_scale * (*z_def_dot)[k];
    const double force = model.step(sample);
    if (static_cast<int>(k) < model.delay() || std::abs(force) < model_of.rho_eps) continue;
    const estimation::SensorSample& aligned = model.aligned();
    const double delivered = -(vehicle.corner.m_s * aligned.zs_ddot + vehicle::springForce(vehicle, aligned.z_def));
    lhs.push_back(delivered);
    rho.push_back(force);
    force_rho += delivered * force;
    rho_rho += force * force;
    force_force += delivered * delivered;
  }
  excited = lhs.size();
  UnitFit fit{zs_ddot_scale, z_def_scale, 1.0, 0.0};
  if (lhs.empty() || !(rho_rho > 0.0) || !(force_force > 0.0)) return fit;
  fit.alpha = force_rho / rho_rho;
  double squares = 0.0;
  for (std::size_t i = 0; i < lhs.size(); ++i) squares += (lhs[i] - fit.alpha * rho[i]) * (lhs[i] - fit.alpha * rho[i]);
  fit.relative_residual = std::sqrt(squares / force_force);
  return fit;
}

}  // namespace

double whiteNoiseFromFourthDifferences(const std::vector<double>& signal) {
  if (signal.size() < 5) return 0.0;
  std::vector<double> magnitude(signal.size() - 4);
  for (std::size_t k = 2; k + 2 < signal.size(); ++k) {
    magnitude[k - 2] = std::abs(signal[k - 2] - 4.0 * signal[k - 1] + 6.0 * signal[k] - 4.0 * signal[k + 1] + signal[k + 2]);
  }
  auto middle = magnitude.begin() + static_cast<std::ptrdiff_t>(magnitude.size() / 2);
  std::nth_element(magnitude.begin(), middle, magnitude.end());
  return 1.4826 * *middle / std::sqrt(70.0);
}

SensorNoise estimateSensorNoise(const io::TimeSeries& log, const std::string& suffix) {
  return {whiteNoiseFromFourthDifferences(log.column("z_def" + suffix)),
          whiteNoiseFromFourthDifferences(log.column("zs_ddot" + suffix))};
}

std::vector<std::string> noiseWarnings(const SensorNoise& noise, const io::GainsFile& gains, const std::string& suffix) {
  std::vector<std::string> warnings;
  const auto check = [&](const std::string& column, double measured, double design, const char* unit, const char* key) {
    if (!(design > 0.0) || !(measured > kNoiseWarningFactor * design)) return;
    warnings.push_back("column '" + column + suffix + "': its noise is about " + numberText(measured, 3) + " " + unit + ", " +
                       numberText(measured / design, 3) + " times the design's assumption (" + numberText(design, 3) + " " +
                       unit + " in " + gains.source + "); alpha_hat will be noisier and may be biased. Redesign for it: " +
                       "a design config with [noise] " + key + " = " + numberText(measured, 3) +
                       ", then `lpvfe design --vehicle " + (gains.vehicle_file.empty() ? std::string("VEHICLE") : gains.vehicle_file) +
                       " --config CONFIG -o GAINS`");
  };
  check("z_def", noise.z_def, gains.noise_z_def, "m", "z_def");
  check("zs_ddot", noise.zs_ddot, gains.noise_zs_ddot, "m/s^2", "zs_ddot");
  return warnings;
}

UnitCheck checkUnits(const io::TimeSeries& log, const io::GainsFile& gains, const std::string& suffix) {
  return checkUnits(log, UnitCheckModel{gains.vehicle, gains.sample_time, gains.rho_eps, gains.source, "lpvfe estimate"}, suffix);
}

UnitCheck checkUnits(const io::TimeSeries& log, const UnitCheckModel& model, const std::string& suffix) {
  const auto& t = log.column("t");
  std::size_t rows = t.size();
  while (rows > 1 && t[rows - 1] - t.front() > kUnitCheckSpan) --rows;
  UnitCheck check;
  std::size_t excited = 0;
  // As read first; then acceleration in g, deflection in mm, both; then each of these with the two sensors'
  // signs opposed (one sensor mounted or logged the other way round). Flipping both signs changes nothing (the
  // damper and spring forces are odd), and the balance cannot tell which of the two is flipped: flipping z_def
  // gives exactly the fit of flipping zs_ddot, so only zs_ddot's sign is tried.
  const double readings[8][2] = {{1.0, 1.0},   {kStandardGravity, 1.0},  {1.0, 1e-3},  {kStandardGravity, 1e-3},
                                 {-1.0, 1.0},  {-kStandardGravity, 1.0}, {-1.0, 1e-3}, {-kStandardGravity, 1e-3}};
  for (const auto& reading : readings) {
    std::size_t count = 0;
    check.fits.push_back(fitUnits(log, model, suffix, reading[0], reading[1], rows, count));
    if (check.fits.size() == 1) excited = count;
  }
  check.decided = excited >= kMinExcitedSamples;
  if (!check.decided) return check;
  const UnitFit& as_read = check.fits.front();
  const auto best = std::min_element(check.fits.begin() + 1, check.fits.end(), [](const UnitFit& a, const UnitFit& b) {
    return a.relative_residual < b.relative_residual;
  });
  const bool fits = best->relative_residual < 0.5 && best->alpha >= 0.2 && best->alpha <= 1.5;
  if (!fits || !(best->relative_residual * 2.0 < as_read.relative_residual)) return check;
  // Appended piece by piece: GCC 12 reports a false -Wrestrict on "literal" + std::string&& at -O2.
  std::string columns, fix;
  const bool in_g = std::abs(best->zs_ddot_scale) != 1.0, flipped = best->zs_ddot_scale < 0.0;
  if (in_g) columns.append("'zs_ddot").append(suffix).append("' looks like it is in g, not m/s^2");
  if (best->z_def_scale != 1.0) {
    if (!columns.empty()) columns.append(", and ");
    columns.append("'z_def").append(suffix).append("' in mm, not m");
  }
  if (flipped) {
    if (!columns.empty()) columns.append(", and ");
    columns.append("'z_def").append(suffix).append("' and 'zs_ddot").append(suffix)
        .append("' have opposite signs to the vehicle's convention (z_def = z_s - z_us, heights and z_s'' positive upwards: "
                "docs/conventions.md): one of the two sensors is mounted or logged the other way round, and the force "
                "balance cannot tell which");
  }
  if (in_g || flipped) {
    fix.append("--scale zs_ddot").append(suffix).append("=").append(numberText(best->zs_ddot_scale));
  }
  if (best->z_def_scale != 1.0) {
    if (!fix.empty()) fix.append(" ");
    fix.append("--scale z_def").append(suffix).append("=0.001");
  }
  if (flipped) {
    std::string other = "--scale z_def";
    other.append(suffix).append("=").append(numberText(-best->z_def_scale));
    fix.append(" (if it is the deflection sensor that is reversed: ");
    if (in_g) fix.append("--scale zs_ddot").append(suffix).append("=9.80665 ");
    fix.append(other).append(")");
  }
  const char* noun = flipped && !in_g && best->z_def_scale == 1.0 ? ": columns " : ": column ";
  std::ostringstream message;
  message << log.source << noun << columns << ": read that way the force balance of the vehicle in " << model.source
          << " fits with a relative residual of " << numberText(best->relative_residual, 2) << " (alpha "
          << numberText(best->alpha, 2) << "), as logged " << numberText(as_read.relative_residual, 2) << " (alpha "
          << numberText(as_read.alpha, 2) << "). Convert the column to SI units and the vehicle's signs";
  if (model.command.empty()) {
    // No --scale to offer: say what to multiply ("--scale zs_ddot=9.80665" reads "zs_ddot x 9.80665").
    std::string factors = fix;
    for (std::size_t at = factors.find("--scale "); at != std::string::npos; at = factors.find("--scale ", at)) factors.erase(at, 8);
    for (std::size_t at = factors.find('='); at != std::string::npos; at = factors.find('=', at)) factors.replace(at, 1, " x ");
    message << " (" << factors << ")";
  } else {
    message << ", or pass " << fix << " to " << model.command;
  }
  throw InputError(message.str());
}

SensorLag estimateSensorLag(const io::TimeSeries& log, const io::GainsFile& gains, const std::string& suffix) {
  return estimateSensorLag(log, UnitCheckModel{gains.vehicle, gains.sample_time, gains.rho_eps, gains.source, "lpvfe estimate"}, suffix);
}

SensorLag estimateSensorLag(const io::TimeSeries& log, const UnitCheckModel& model_of, const std::string& suffix) {
  const auto& t = log.column("t");
  std::size_t rows = t.size();
  while (rows > 1 && t[rows - 1] - t.front() > kUnitCheckSpan) --rows;
  const auto& z_def = log.column("z_def" + suffix);
  const auto& zs_ddot = log.column("zs_ddot" + suffix);
  const auto& d_c = log.column("d_c" + suffix);
  const std::vector<double>* z_def_dot = log.has("z_def_dot" + suffix) ? &log.column("z_def_dot" + suffix) : nullptr;
  const vehicle::VehicleParameters& vehicle = model_of.vehicle;
  // The model force and the spring force once, at the aligned sample (index k - delay of raw sample k).
  estimation::OnlineDamperModel model(vehicle.damper, estimation::RateOptions{}, model_of.sample_time);
  std::vector<std::size_t> index;
  std::vector<double> rho, spring;
  for (std::size_t k = 0; k < rows; ++k) {
    estimation::SensorSample sample;
    sample.z_def = z_def[k];
    sample.zs_ddot = zs_ddot[k];
    sample.d_c = std::clamp(d_c[k], 0.0, 1.0);
    if (z_def_dot) sample.z_def_dot = (*z_def_dot)[k];
    const double force = model.step(sample);
    if (static_cast<int>(k) < model.delay() || std::abs(force) < model_of.rho_eps) continue;
    const std::size_t aligned = k - static_cast<std::size_t>(model.delay());
    if (aligned < static_cast<std::size_t>(kMaxSensorLagSamples) || aligned + static_cast<std::size_t>(kMaxSensorLagSamples) >= rows) continue;
    index.push_back(aligned);
    rho.push_back(force);
    spring.push_back(vehicle::springForce(vehicle, model.aligned().z_def));
  }
  SensorLag lag;
  lag.decided = index.size() >= kMinExcitedSamples;
  if (!lag.decided) return lag;
  // For each shift, the least-squares alpha of -(m_s zs_ddot[k + s] + F_s[k]) = alpha F_ER[k] and its relative
  // residual. (Fitting a gain of zs_ddot as well, so that a scale error could not look like a delay, made the
  // delay itself poorly determined: 1 ms went unseen and 5 ms read 4.6. So the gain is the vehicle's, and the
  // warning names a scale error among the causes.)
  const auto fit = [&](int shift, double& alpha) {
    double force_rho = 0.0, rho_rho = 0.0, force_force = 0.0;
    for (std::size_t i = 0; i < index.size(); ++i) {
      const double delivered = -(vehicle.corner.m_s * zs_ddot[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(index[i]) + shift)] + spring[i]);
      force_rho += delivered * rho[i];
      rho_rho += rho[i] * rho[i];
      force_force += delivered * delivered;
    }
    alpha = rho_rho > 0.0 ? force_rho / rho_rho : 0.0;
    // ||lhs - alpha rho||^2 = ||lhs||^2 - alpha^2 ||rho||^2 at the least-squares alpha
    return force_force > 0.0 ? std::sqrt(std::max(0.0, force_force - alpha * alpha * rho_rho) / force_force) : 1.0;
  };
  std::vector<double> residual(2 * kMaxSensorLagSamples + 1), alpha(residual.size());
  for (int s = -kMaxSensorLagSamples; s <= kMaxSensorLagSamples; ++s) {
    const auto at = static_cast<std::size_t>(s + kMaxSensorLagSamples);
    residual[at] = fit(s, alpha[at]);
  }
  const std::size_t best = static_cast<std::size_t>(std::min_element(residual.begin(), residual.end()) - residual.begin());
  double offset = 0.0;  // the parabola's vertex through best - 1, best, best + 1
  if (best > 0 && best + 1 < residual.size()) {
    const double left = residual[best - 1], mid = residual[best], right = residual[best + 1];
    const double curvature = left - 2.0 * mid + right;
    if (curvature > 0.0) offset = std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
  }
  const std::size_t zero = static_cast<std::size_t>(kMaxSensorLagSamples);
  lag.samples = static_cast<double>(best) - static_cast<double>(zero) + offset;
  lag.seconds = lag.samples * model_of.sample_time;
  lag.residual_as_logged = residual[zero];
  lag.residual_at_best = residual[best];
  lag.alpha_as_logged = alpha[zero];
  lag.alpha_at_best = alpha[best];
  return lag;
}

std::string sensorLagWarning(const SensorLag& lag, const std::string& source, const std::string& suffix) {
  if (!lag.significant()) return "";
  std::ostringstream text;
  const double ms = 1e3 * std::abs(lag.seconds);
  text << source << ": column 'zs_ddot" << suffix << "' is " << (lag.seconds > 0.0 ? "late" : "early") << " against 'z_def" << suffix
       << "' by about " << numberText(ms, 2) << " ms (a delay between the two sensors' paths, or a low-pass filter on the "
       << "accelerometer): the vehicle's force balance fits with a relative residual of " << numberText(lag.residual_at_best, 2)
       << " (alpha " << numberText(lag.alpha_at_best, 3) << ") with it shifted " << (lag.seconds > 0.0 ? "earlier" : "later")
       << ", " << numberText(lag.residual_as_logged, 2) << " (alpha " << numberText(lag.alpha_as_logged, 3)
       << ") as logged (a scale error of zs_ddot or m_s can shift the best fit too, by under 1 ms for 10 %). The observer takes the two as simultaneous: alpha_hat is biased (about -0.025 per ms on the "
       << "Appendix-A drive). Align them: rerun with --shift zs_ddot" << suffix << "=" << numberText(-lag.seconds, 2);
  return text.str();
}

}  // namespace lpvfe::sim
