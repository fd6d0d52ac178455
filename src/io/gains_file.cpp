#include "lpvfe/io/gains_file.h"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include "io/toml_document.h"
#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/gains_checks.h"
#include "lpvfe/io/gains_digest.h"

namespace lpvfe::io {
namespace {

using detail::NumberRule;
using detail::TomlTable;

// Shortest text that reads back as the same double: a gains file round-trips exactly.
std::string number(double value) {
  // Shortest form, exact; but "-0" would read back as the integer 0 and lose its sign, so a negative zero
  // is written as a float. (The digest does not tell the two zeros apart; a design read back equals the
  // written one bit for bit, as a campaign's MPI ranks rely on.)
  if (value == 0.0 && std::signbit(value)) return "-0.0";
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  std::string text(buffer.data(), result.ptr);
  // TOML needs a decimal point or exponent for a float; "1" would read back as an integer (still accepted).
  return text;
}

// A limit or a bound that may be absent: the number, or "none" (+inf) as limitOrNone reads it.
std::string limitText(double value) { return std::isfinite(value) ? number(value) : std::string("\"none\""); }

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

void writeMatrix(std::ostream& out, const std::string& key, const Eigen::MatrixXd& M) {
  out << key << " = [";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    out << (i ? ",\n  [" : "\n  [");
    for (Eigen::Index j = 0; j < M.cols(); ++j) out << (j ? ", " : "") << number(M(i, j));
    out << "]";
  }
  out << "\n]\n";
}

// A list of equally sized matrices, one flattened row-major matrix per row.
void writeMatrixList(std::ostream& out, const std::string& key, const std::vector<Eigen::MatrixXd>& list) {
  out << key << " = [";
  for (std::size_t k = 0; k < list.size(); ++k) {
    out << (k ? ",\n  [" : "\n  [");
    const Eigen::MatrixXd& M = list[k];
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      for (Eigen::Index j = 0; j < M.cols(); ++j) out << ((i || j) ? ", " : "") << number(M(i, j));
    out << "]";
  }
  out << "\n]\n";
}

void writeVector(std::ostream& out, const std::string& key, const std::vector<double>& v) {
  out << key << " = [";
  for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << number(v[i]);
  out << "]\n";
}

Eigen::MatrixXd readMatrix(const TomlTable& table, const std::string& key, Eigen::Index rows, Eigen::Index cols) {
  const auto data = table.optionalNumberRows(key);
  if (!data) table.fail(key, "is missing (a " + std::to_string(rows) + " x " + std::to_string(cols) + " matrix)");
  if (static_cast<Eigen::Index>(data->size()) != rows) {
    table.fail(key, "must have " + std::to_string(rows) + " rows for this model, got " + std::to_string(data->size()) +
                        " (was the file made for another model?)");
  }
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const auto& row = (*data)[static_cast<std::size_t>(i)];
    if (static_cast<Eigen::Index>(row.size()) != cols) {
      table.fail(key, "row " + std::to_string(i + 1) + " must have " + std::to_string(cols) + " entries, got " +
                          std::to_string(row.size()));
    }
    for (Eigen::Index j = 0; j < cols; ++j) M(i, j) = row[static_cast<std::size_t>(j)];
  }
  return M;
}

std::vector<Eigen::MatrixXd> readMatrixList(const TomlTable& table, const std::string& key, std::size_t count,
                                            Eigen::Index rows, Eigen::Index cols) {
  const auto data = table.optionalNumberRows(key);
  if (!data) table.fail(key, "is missing");
  if (data->size() != count) {
    table.fail(key, "must hold " + std::to_string(count) + " matrices (one per grid point), got " + std::to_string(data->size()));
  }
  std::vector<Eigen::MatrixXd> list;
  for (std::size_t k = 0; k < count; ++k) {
    const auto& flat = (*data)[k];
    if (static_cast<Eigen::Index>(flat.size()) != rows * cols) {
      table.fail(key, "entry " + std::to_string(k + 1) + " must hold " + std::to_string(rows * cols) + " numbers, got " +
                          std::to_string(flat.size()));
    }
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) M(i, j) = flat[static_cast<std::size_t>(i * cols + j)];
    list.push_back(M);
  }
  return list;
}

std::vector<double> readVector(const TomlTable& table, const std::string& key) {
  const auto v = table.optionalNumberArray(key);
  if (!v) table.fail(key, "is missing");
  return *v;
}

// The whole file, as writeGainsFile writes it and readGains reads it.
void writeGains(std::ostream& out, const GainsFile& g) {
  out << "# lpvfe observer gains file: written by `lpvfe design`, read by analyze, estimate, simulate, codegen.\n"
      << "# SI units. x_a = [z_s, z_s', z_us, z_us', alpha, w_m...], y = [z_def, z_s''], rho = F_ER (N).\n"
      << "format = \"lpvfe-gains\"\nformat_version = " << kGainsFormatVersion << "\n"
      << "software_version = " << quoted(g.software_version) << "\ncreated = " << quoted(g.created) << "\n"
      << "# CRC-64 of the canonical content (io/gains_digest.h): readers refuse an edited file unless\n"
      << "# --allow-edited-gains. Do not edit; redesign with `lpvfe design`.\n"
      << "digest = " << quoted(gainsDigest(g)) << "\n\n";
  const vehicle::VehicleParameters& v = g.vehicle;
  out << "[vehicle]\nfile = " << quoted(g.vehicle_file) << "\nname = " << quoted(v.name) << "\nm_s = " << number(v.corner.m_s)
      << "\nm_us = " << number(v.corner.m_us) << "\nk_s = " << number(v.corner.k_s) << "\nk_t = " << number(v.corner.k_t)
      << "\nk_s3 = " << number(v.spring.k_s3) << "\nbump_stop_gap = " << number(v.spring.bump_stop_gap)
      << "\nbump_stop_k = " << number(v.spring.bump_stop_k) << "\n\n";
  const vehicle::DamperParameters& d = v.damper;
  out << "[damper]\nk_nom = " << number(d.k_nom) << "\nc_nom = " << number(d.c_nom) << "\ntau = " << number(d.tau)
      << "\nbeta1 = " << number(d.beta1) << "\nbeta2 = " << number(d.beta2) << "\nforce_max = " << limitText(d.force_max)
      << "\nsmooth_sign_velocity = " << number(d.smooth_sign_velocity) << "\n\n";
  out << "[road_model]\nkind = " << quoted(toName(g.road_model)) << "\nparameter = " << number(g.road_parameter)
      << "  # sine: angular frequency, rad/s; first-order: corner, rad/s\n\n";
  out << "[noise]\nz_def = " << number(g.noise_z_def) << "\nzs_ddot = " << number(g.noise_zs_ddot)
      << "\nroad = " << number(g.noise_road) << "\ndamper_force = " << number(g.noise_force) << "\n\n";
  out << "[design]\nscheduling = " << quoted(toName(g.scheduling)) << "\nobjective = " << quoted(toName(g.objective))
      << "\nrho_max = " << number(g.rho_max) << "\nrho_eps = " << number(g.rho_eps) << "\ndecay_rate = " << number(g.decay_rate)
      << "\nmax_pole_magnitude = " << number(g.max_pole_magnitude) << "\ntheta = " << number(g.theta);
  if (g.pole_disk_center != 0.0) out << "\npole_disk_center = " << number(g.pole_disk_center);
  if (g.min_damping_ratio != 0.0) out << "\nmin_damping_ratio = " << number(g.min_damping_ratio);
  if (g.performance_output != PerformanceOutput::kAlpha)
    out << "\nperformance_output = " << quoted(toName(g.performance_output))
        << "  # the synthesis weighed every error state: trace_n and gamma_inf bound their channel, e_alpha's among them";
  out << "\ntrace_n = " << number(g.trace_n) << "  # bound on ||T_{e_alpha nu}||_2^2 (the paper's gamma_H2)"
      << "\ngamma_inf = " << number(g.gamma_inf) << "  # bound on ||T_{e_alpha dw}||_inf, 1/m"
      << "\ncertified_h2 = " << limitText(g.certified_h2) << "  # the delivered gains' own bound on ||T_{e_alpha nu}||_2 (a norm)"
      << "\ncertified_hinf = " << limitText(g.certified_hinf) << "  # the delivered gains' own bound on ||T_{e_alpha dw}||_inf, 1/m"
      << "\nsolver_status = " << quoted(g.solver_status) << "\nsolver_report = " << quoted(g.solver_report)
      << "\nguarantee = " << quoted(g.guarantee) << "\n\n";
  out << "[verification]\npoints = " << g.verification_points << "\nfailures_in_scope = " << g.verification_failures_in_scope
      << "\nfailures_out_of_scope = " << g.verification_failures_out_of_scope
      << "\nworst_abscissa_in_scope = " << number(g.verification_worst_abscissa) << "\n\n";
  out << "[model]\nstates = " << g.states() << "\nalpha_index = " << g.alpha_index << "\n";
  writeMatrix(out, "A0", g.A0);
  writeMatrix(out, "A1", g.A1);
  writeMatrix(out, "C0", g.C0);
  writeMatrix(out, "C1", g.C1);
  writeMatrix(out, "B_w", g.B_w);
  writeMatrix(out, "B_nu", g.B_nu);
  writeMatrix(out, "D_nu", g.D_nu);
  out << "\n[gains]\n";
  writeVector(out, "vertex_rho", g.vertex_rho);
  writeMatrixList(out, "vertex_gain", g.vertex_gain);
  out << "\n[discrete]\nmethod = \"foh\"\nsample_time = " << number(g.sample_time)
      << "\ninterpolation_error = " << number(g.interpolation_error) << "\n";
  writeVector(out, "rho_grid", g.rho_grid);
  writeMatrixList(out, "phi", g.phi);
  writeMatrixList(out, "gamma", g.gamma);
  writeMatrixList(out, "gamma_ramp", g.gamma_ramp);
}

// Reads a parsed gains file; `path` names it in the result's source and its warnings.
GainsFile readGains(const TomlTable& root, const std::string& path, const GainsReadOptions& options) {
  if (root.optionalString("format").value_or("") != "lpvfe-gains") {
    root.failFile("not an lpvfe gains file (key 'format' must be \"lpvfe-gains\"; `lpvfe design` writes them)");
  }
  const double version = root.number("format_version", NumberRule::kPositive);
  if (version != kGainsFormatVersion) {
    root.fail("format_version", "is " + detail::formatNumber(version) + "; this lpvfe reads version " +
                                    std::to_string(kGainsFormatVersion));
  }
  GainsFile g;
  g.source = path;
  g.software_version = root.string("software_version");
  g.created = root.string("created");
  g.digest = root.optionalString("digest").value_or("");
  const TomlTable vehicle_table = root.table("vehicle");
  g.vehicle_file = vehicle_table.string("file");
  g.vehicle.name = vehicle_table.string("name");
  g.vehicle.corner.m_s = vehicle_table.number("m_s", NumberRule::kPositive);
  g.vehicle.corner.m_us = vehicle_table.number("m_us", NumberRule::kPositive);
  g.vehicle.corner.k_s = vehicle_table.number("k_s", NumberRule::kPositive);
  g.vehicle.corner.k_t = vehicle_table.number("k_t", NumberRule::kPositive);
  g.vehicle.spring.k_s3 = vehicle_table.number("k_s3", NumberRule::kNonNegative);
  g.vehicle.spring.bump_stop_gap = vehicle_table.number("bump_stop_gap", NumberRule::kNonNegative);
  g.vehicle.spring.bump_stop_k = vehicle_table.number("bump_stop_k", NumberRule::kNonNegative);
  const TomlTable damper = root.table("damper");
  vehicle::DamperParameters& d = g.vehicle.damper;
  d.k_nom = damper.number("k_nom", NumberRule::kNonNegative);
  d.c_nom = damper.number("c_nom", NumberRule::kNonNegative);
  d.tau = damper.number("tau", NumberRule::kPositive);
  d.beta1 = damper.number("beta1", NumberRule::kNonNegative);
  d.beta2 = damper.number("beta2", NumberRule::kPositive);
  d.force_max = damper.limitOrNone("force_max", std::numeric_limits<double>::infinity());
  d.smooth_sign_velocity = damper.number("smooth_sign_velocity", NumberRule::kNonNegative);
  const TomlTable road = root.table("road_model");
  g.road_model = parseRoadKind(road.string("kind"), road.file(), road.keyPath("kind"));
  g.road_parameter = road.number("parameter", NumberRule::kPositive);
  const TomlTable noise = root.table("noise");
  g.noise_z_def = noise.number("z_def", NumberRule::kNonNegative);
  g.noise_zs_ddot = noise.number("zs_ddot", NumberRule::kNonNegative);
  g.noise_road = noise.number("road", NumberRule::kNonNegative);
  g.noise_force = noise.number("damper_force", NumberRule::kNonNegative);
  const TomlTable design = root.table("design");
  g.scheduling = parseScheduling(design.string("scheduling"), design.file(), design.keyPath("scheduling"));
  g.objective = parseObjective(design.string("objective"), design.file(), design.keyPath("objective"));
  g.rho_max = design.number("rho_max", NumberRule::kPositive);
  g.rho_eps = design.number("rho_eps", NumberRule::kNonNegative);
  g.decay_rate = design.number("decay_rate", NumberRule::kNonNegative);
  g.max_pole_magnitude = design.number("max_pole_magnitude", NumberRule::kNonNegative);
  g.theta = design.number("theta", NumberRule::kNonNegative);
  g.pole_disk_center = design.number("pole_disk_center", 0.0, NumberRule::kNonNegative);
  g.min_damping_ratio = design.number("min_damping_ratio", 0.0, NumberRule::kFraction);
  if (const auto output = design.optionalString("performance_output"))
    g.performance_output = parsePerformanceOutput(*output, design.file(), design.keyPath("performance_output"));
  g.trace_n = design.number("trace_n", NumberRule::kNonNegative);
  g.gamma_inf = design.number("gamma_inf", NumberRule::kNonNegative);
  g.certified_h2 = design.limitOrNone("certified_h2", std::numeric_limits<double>::infinity());
  g.certified_hinf = design.limitOrNone("certified_hinf", std::numeric_limits<double>::infinity());
  g.solver_status = design.string("solver_status");
  g.solver_report = design.string("solver_report");
  g.guarantee = design.string("guarantee");
  const TomlTable verification = root.table("verification");
  g.verification_points = static_cast<int>(verification.unsignedInteger("points", 0));
  g.verification_failures_in_scope = static_cast<int>(verification.unsignedInteger("failures_in_scope", 0));
  g.verification_failures_out_of_scope = static_cast<int>(verification.unsignedInteger("failures_out_of_scope", 0));
  g.verification_worst_abscissa = verification.number("worst_abscissa_in_scope");

  const TomlTable model = root.table("model");
  const double states = model.number("states", NumberRule::kPositive);
  if (states != 6 && states != 7) {
    model.fail("states", "is " + detail::formatNumber(states) +
                             "; this lpvfe's quarter-car observer has 6 (first-order road) or 7 (sine road) states");
  }
  const auto n = static_cast<Eigen::Index>(states);
  g.alpha_index = static_cast<int>(model.unsignedInteger("alpha_index", 4));
  if (g.alpha_index != 4) model.fail("alpha_index", "must be 4 (x_a = [x; alpha; w_m])");
  g.A0 = readMatrix(model, "A0", n, n);
  g.A1 = readMatrix(model, "A1", n, n);
  g.C0 = readMatrix(model, "C0", 2, n);
  g.C1 = readMatrix(model, "C1", 2, n);
  g.B_w = readMatrix(model, "B_w", n, 1);
  const auto nu = model.optionalNumberRows("B_nu");
  const Eigen::Index noise_inputs = nu && !nu->empty() ? static_cast<Eigen::Index>(nu->front().size()) : 0;
  g.B_nu = readMatrix(model, "B_nu", n, noise_inputs);
  g.D_nu = readMatrix(model, "D_nu", 2, noise_inputs);
  const TomlTable gains = root.table("gains");
  g.vertex_rho = readVector(gains, "vertex_rho");
  if (g.vertex_rho.size() != 2) gains.fail("vertex_rho", "must hold the 2 design points");
  g.vertex_gain = readMatrixList(gains, "vertex_gain", 2, n, 2);
  const TomlTable discrete = root.table("discrete");
  if (discrete.string("method") != "foh") discrete.fail("method", "must be \"foh\" (first-order hold)");
  g.sample_time = discrete.number("sample_time", NumberRule::kPositive);
  g.interpolation_error = discrete.number("interpolation_error", NumberRule::kNonNegative);
  g.rho_grid = readVector(discrete, "rho_grid");
  if (g.rho_grid.size() < 2) discrete.fail("rho_grid", "must hold at least 2 points");
  for (std::size_t i = 1; i < g.rho_grid.size(); ++i) {
    if (!(g.rho_grid[i] >= g.rho_grid[i - 1])) discrete.fail("rho_grid", "must be ascending (entry " + std::to_string(i + 1) + ")");
  }
  g.phi = readMatrixList(discrete, "phi", g.rho_grid.size(), n, n);
  g.gamma = readMatrixList(discrete, "gamma", g.rho_grid.size(), n, 3);
  g.gamma_ramp = readMatrixList(discrete, "gamma_ramp", g.rho_grid.size(), n, 3);
  checkGainsPlausible(g);
  // Last, so that a file edited into nonsense is refused for the nonsense, naming the key.
  const std::string computed = gainsDigest(g);
  if (g.digest.empty()) {
    g.load_warnings.push_back(path + ": no 'digest' key (a gains file from before lpvfe had them): its content is checked, " +
                              "but an edit cannot be detected; redesign with `lpvfe design` to get one");
  } else if (g.digest != computed) {
    const std::string what = "key 'digest' is " + g.digest + ", but the content's digest is " + computed +
                             ": the file was edited after `lpvfe design` wrote it";
    if (!options.allow_edited) {
      root.failFile(what + "; redesign with `lpvfe design`, or pass --allow-edited-gains to use it as it is");
    }
    g.load_warnings.push_back(path + ": " + what + "; used as it is (--allow-edited-gains)");
  }
  return g;
}

}  // namespace

void writeGainsFile(const GainsFile& g, const std::string& path) {
  writeFileAtomically(path, [&](std::ostream& out) { writeGains(out, g); });
}

std::string gainsFileText(const GainsFile& g) {
  std::ostringstream out;
  writeGains(out, g);
  return out.str();
}

GainsFile readGainsFile(const std::string& path, const GainsReadOptions& options) {
  return readGains(TomlTable::parseFile(path), path, options);
}

GainsFile parseGainsText(const std::string& text, const std::string& label, const GainsReadOptions& options) {
  return readGains(TomlTable::parseText(text, label), label, options);
}

}  // namespace lpvfe::io
