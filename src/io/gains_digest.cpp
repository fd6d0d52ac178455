// Canonical content and digest of a gains file. See gains_digest.h.
#include "lpvfe/io/gains_digest.h"

#include <array>
#include <boost/crc.hpp>
#include <charconv>
#include <cmath>

namespace lpvfe::io {
namespace {

class Canonical {
 public:
  void number(const char* key, double value) {
    text_ += key;
    text_ += '=';
    append(value);
    text_ += '\n';
  }
  void integer(const char* key, long long value) {
    text_ += key;
    text_ += '=';
    text_ += std::to_string(value);
    text_ += '\n';
  }
  void string(const char* key, const std::string& value) {
    text_ += key;
    text_ += '=';
    text_ += std::to_string(value.size());  // the length first: no value can imitate a following key
    text_ += ':';
    text_ += value;
    text_ += '\n';
  }
  void matrix(const std::string& key, const Eigen::MatrixXd& M) {
    text_ += key;
    text_ += '=';
    text_ += std::to_string(M.rows());
    text_ += 'x';
    text_ += std::to_string(M.cols());
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      for (Eigen::Index j = 0; j < M.cols(); ++j) {
        text_ += (i || j) ? ',' : ':';
        append(M(i, j));
      }
    }
    text_ += '\n';
  }
  void list(const char* key, const std::vector<Eigen::MatrixXd>& matrices) {
    integer((std::string(key) + ".count").c_str(), static_cast<long long>(matrices.size()));
    for (std::size_t k = 0; k < matrices.size(); ++k) matrix(std::string(key) + "[" + std::to_string(k) + "]", matrices[k]);
  }
  void vector(const char* key, const std::vector<double>& values) {
    text_ += key;
    text_ += '=';
    text_ += std::to_string(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      text_ += i ? ',' : ':';
      append(values[i]);
    }
    text_ += '\n';
  }
  std::string take() { return std::move(text_); }

 private:
  void append(double value) {
    if (std::isinf(value)) {
      text_ += value > 0 ? "inf" : "-inf";  // force_max "none"
      return;
    }
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value + 0.0);  // -0 -> 0
    text_.append(buffer.data(), result.ptr);
  }
  std::string text_;
};

}  // namespace

std::string canonicalGainsContent(const GainsFile& g) {
  Canonical c;
  c.integer("format_version", kGainsFormatVersion);
  c.string("software_version", g.software_version);
  c.string("created", g.created);
  c.string("vehicle.file", g.vehicle_file);
  c.string("vehicle.name", g.vehicle.name);
  c.number("vehicle.m_s", g.vehicle.corner.m_s);
  c.number("vehicle.m_us", g.vehicle.corner.m_us);
  c.number("vehicle.k_s", g.vehicle.corner.k_s);
  c.number("vehicle.k_t", g.vehicle.corner.k_t);
  c.number("vehicle.k_s3", g.vehicle.spring.k_s3);
  c.number("vehicle.bump_stop_gap", g.vehicle.spring.bump_stop_gap);
  c.number("vehicle.bump_stop_k", g.vehicle.spring.bump_stop_k);
  const vehicle::DamperParameters& d = g.vehicle.damper;
  c.number("damper.k_nom", d.k_nom);
  c.number("damper.c_nom", d.c_nom);
  c.number("damper.tau", d.tau);
  c.number("damper.beta1", d.beta1);
  c.number("damper.beta2", d.beta2);
  c.number("damper.force_max", d.force_max);
  c.number("damper.smooth_sign_velocity", d.smooth_sign_velocity);
  c.string("road_model.kind", toName(g.road_model));
  c.number("road_model.parameter", g.road_parameter);
  c.number("noise.z_def", g.noise_z_def);
  c.number("noise.zs_ddot", g.noise_zs_ddot);
  c.number("noise.road", g.noise_road);
  c.number("noise.damper_force", g.noise_force);
  c.string("design.scheduling", toName(g.scheduling));
  c.string("design.objective", toName(g.objective));
  c.number("design.rho_max", g.rho_max);
  c.number("design.rho_eps", g.rho_eps);
  c.number("design.decay_rate", g.decay_rate);
  c.number("design.max_pole_magnitude", g.max_pole_magnitude);
  c.number("design.theta", g.theta);
  // Only when not the default: files from before the key existed keep their digest.
  if (g.performance_output != PerformanceOutput::kAlpha) c.string("design.performance_output", toName(g.performance_output));
  if (g.pole_disk_center != 0.0) c.number("design.pole_disk_center", g.pole_disk_center);
  if (g.min_damping_ratio != 0.0) c.number("design.min_damping_ratio", g.min_damping_ratio);
  c.number("design.trace_n", g.trace_n);
  c.number("design.gamma_inf", g.gamma_inf);
  // Only when certified: a file from before these keys existed keeps its digest (absent means not certified).
  if (std::isfinite(g.certified_h2)) c.number("design.certified_h2", g.certified_h2);
  if (std::isfinite(g.certified_hinf)) c.number("design.certified_hinf", g.certified_hinf);
  c.string("design.solver_status", g.solver_status);
  c.string("design.solver_report", g.solver_report);
  c.string("design.guarantee", g.guarantee);
  c.integer("verification.points", g.verification_points);
  c.integer("verification.failures_in_scope", g.verification_failures_in_scope);
  c.integer("verification.failures_out_of_scope", g.verification_failures_out_of_scope);
  c.number("verification.worst_abscissa_in_scope", g.verification_worst_abscissa);
  c.integer("model.alpha_index", g.alpha_index);
  c.matrix("model.A0", g.A0);
  c.matrix("model.A1", g.A1);
  c.matrix("model.C0", g.C0);
  c.matrix("model.C1", g.C1);
  c.matrix("model.B_w", g.B_w);
  c.matrix("model.B_nu", g.B_nu);
  c.matrix("model.D_nu", g.D_nu);
  c.vector("gains.vertex_rho", g.vertex_rho);
  c.list("gains.vertex_gain", g.vertex_gain);
  c.number("discrete.sample_time", g.sample_time);
  c.number("discrete.interpolation_error", g.interpolation_error);
  c.vector("discrete.rho_grid", g.rho_grid);
  c.list("discrete.phi", g.phi);
  c.list("discrete.gamma", g.gamma);
  c.list("discrete.gamma_ramp", g.gamma_ramp);
  return c.take();
}

unsigned long long crc64(const std::string& bytes) {
  boost::crc_optimal<64, 0x42F0E1EBA9EA3693ULL, ~0ULL, ~0ULL, true, true> crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

std::string gainsDigest(const GainsFile& gains) {
  const unsigned long long value = crc64(canonicalGainsContent(gains));
  std::array<char, 17> hex{};
  const auto result = std::to_chars(hex.data(), hex.data() + hex.size(), value, 16);
  const std::string digits(hex.data(), result.ptr);
  return "crc64:" + std::string(16 - digits.size(), '0') + digits;
}

}  // namespace lpvfe::io
