#include "lpvfe/vehicle/hysteretic_damper.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lpvfe::vehicle {
namespace {

const HysteresisParameters& checked(const HysteresisParameters& h) {
  const bool finite = std::isfinite(h.x0) && std::isfinite(h.n) && std::isfinite(h.beta) && std::isfinite(h.gamma);
  if (!finite || !(h.x0 > 0.0) || !(h.n >= 1.0) || !(h.beta > 0.0) || !(h.gamma > -h.beta) || !(h.gamma <= h.beta)) {
    std::ostringstream message;
    message << "Bouc-Wen hysteresis parameters out of range: need x0 > 0 m (got " << h.x0 << "), n >= 1 (got "
            << h.n << "), beta > 0 (got " << h.beta << ") and -beta < gamma <= beta (got gamma = " << h.gamma << ")";
    throw std::invalid_argument(message.str());
  }
  return h;
}

}  // namespace

HystereticDamper::HystereticDamper(const DamperParameters& damper, const HysteresisParameters& hysteresis)
    : damper_(damper), hysteresis_(checked(hysteresis)) {}

double HystereticDamper::hysteresisRate(double z, double z_def_dot) const {
  const HysteresisParameters& h = hysteresis_;
  const double magnitude = std::abs(z);
  const double power = std::pow(magnitude, h.n - 1.0);  // |z|^(n-1); n >= 1, so finite at z = 0
  return (h.a() * z_def_dot - h.beta * std::abs(z_def_dot) * power * z - h.gamma * z_def_dot * power * magnitude) /
         h.x0;
}

double HystereticDamper::staticForce(double z_def, double z_def_dot, double z, double d_c) const {
  const DamperParameters& p = damper_.parameters();
  return p.k_nom * z_def + p.c_nom * z_def_dot + damper_.controlledForce(d_c) * z;
}

double HystereticDamper::saturatedStaticForce(double z_def, double z_def_dot, double z, double d_c) const {
  const double limit = damper_.parameters().force_max;
  return std::clamp(staticForce(z_def, z_def_dot, z, d_c), -limit, limit);
}

double HystereticDamper::forceRate(double force, double z_def, double z_def_dot, double z, double d_c) const {
  return (saturatedStaticForce(z_def, z_def_dot, z, d_c) - force) / damper_.parameters().tau;
}

}  // namespace lpvfe::vehicle
