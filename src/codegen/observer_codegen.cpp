#include "lpvfe/codegen/observer_codegen.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "lpvfe/error.h"
#include "lpvfe/estimation/rate_estimator.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/kernel_source.h"
#include "lpvfe/version.h"

// The generator writes data only: the run-time code is the kernel (src/kernel/lpvfe_kernel.[ch]), copied from
// the bytes CMake embedded at build time (lpvfe/kernel_source.h), the same files the library compiles. The
// constants are read from the kernel designs the library's own classes build (LpvObserver::kernelDesign,
// FaultVerdict::kernelDesign) and printed as C99 designated initialisers of lpvfe_estimator_design, so a
// renamed or retyped field of the kernel is a compile error of the generated code, not a silent shift.

namespace lpvfe::codegen {

int FlopCount::total() const {
  int sum = 0;
  for (const Block& b : blocks) sum += b.flops;
  return sum;
}

int FlopCount::mathCalls() const {
  int sum = 0;
  for (const Block& b : blocks) sum += b.math_calls;
  return sum;
}

namespace {

// Text of the target precision: the real type's literals and math functions.
class Target {
 public:
  Target(Precision precision, std::string source) : single_(precision == Precision::kFloat), source_(std::move(source)) {}

  bool single() const { return single_; }
  const char* real() const { return single_ ? "float" : "double"; }
  // A literal that reads back as `value` (double), or as the float nearest to it.
  std::string lit(double value, const std::string& field = "a constant") const {
    if (!std::isfinite(value) || (single_ && !std::isfinite(static_cast<float>(value)))) {
      throw InputError(source_ + ": " + field + " = " + std::to_string(value) + " is not finite in " + real() +
                       " precision; cannot generate code for it");
    }
    char buffer[64];
    const auto result = single_ ? std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(value))
                                : std::to_chars(buffer, buffer + sizeof buffer, value);
    std::string text(buffer, result.ptr);
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    if (text.find('.') == std::string::npos && text.find('e') != std::string::npos) {
      text.insert(text.find('e'), ".0");  // 1e-05 -> 1.0e-05: clearly a floating literal
    }
    return single_ ? text + "f" : text;
  }
  std::string math(const std::string& name) const { return single_ ? name + "f" : name; }
  std::size_t realBytes() const { return single_ ? 4 : 8; }

 private:
  bool single_;
  std::string source_;
};

std::string embedded(const unsigned char* bytes, std::size_t size) { return std::string(reinterpret_cast<const char*>(bytes), size); }

// Everything the generated code needs, from the library's classes.
struct Design {
  const io::GainsFile* gains = nullptr;
  CodegenOptions options;
  estimation::LpvObserver observer;  // owns the tables its kernel design points into
  estimation::FaultVerdict verdict;
  Design(const io::GainsFile& g, const CodegenOptions& o)
      : gains(&g),
        options(o),
        observer(g, o.observer),
        verdict(estimation::VerdictOptions{o.alarm, o.mismatch_threshold}, g.sample_time) {}
  const lpvfe_lpv_design& lpv() const { return observer.kernelDesign(); }
  bool usesMath() const {
    const lpvfe_damper_design& d = lpv().damper;
    return d.sign_velocity > 0.0 || d.beta2 != 1.0;
  }
  // The float build's fused multiply-adds: fmaf of <math.h> (LPVFE_FMA).
  bool fused() const { return options.precision == Precision::kFloat; }
};

// The library's checks first (the definition of a usable gains file and options), then the generator's own.
std::unique_ptr<Design> makeDesign(const io::GainsFile& gains, const CodegenOptions& options) {
  std::unique_ptr<Design> d;
  try {
    d = std::make_unique<Design>(gains, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(gains.source + ": cannot generate an observer: " + e.what());
  }
  const vehicle::SpringNonlinearity& s = gains.vehicle.spring;
  for (const auto& [name, value] : {std::pair{"k_s3", s.k_s3}, {"bump_stop_gap", s.bump_stop_gap}, {"bump_stop_k", s.bump_stop_k}}) {
    if (!std::isfinite(value) || value < 0.0) {
      throw InputError(gains.source + ": [vehicle] " + name + " = " + std::to_string(value) +
                       ": the generator knows the spring k_s z + k_s3 z^3 + bump stops with finite k_s3, gap, k >= 0");
    }
  }
  const lpvfe_lpv_design& lpv = d->lpv();
  for (unsigned k = 0; k < lpv.segment_count; ++k) {
    if (lpv.segments[k].first == lpv.segments[k].last) {
      throw InputError(gains.source + ": key 'discrete.rho_grid' has a segment of one point (entry " +
                       std::to_string(lpv.segments[k].first + 1) + "); the observer interpolates between two");
    }
  }
  return d;
}

// Flops (+, -, *, /) of one step on its most expensive path (observer started, alpha updating, verdict
// available), per block of the kernel's code for this design; tanh/pow calls apart.
FlopCount countFlops(const Design& d) {
  const lpvfe_lpv_design& lpv = d.lpv();
  const lpvfe_damper_design& damper = lpv.damper;
  const bool smooth = damper.sign_velocity > 0.0, linear_duty = damper.beta2 == 1.0;
  const int n = static_cast<int>(lpv.states);
  FlopCount f;
  if (damper.rate.centred) {
    f.blocks.push_back({"centred rate estimate", 3 * static_cast<int>(damper.rate.delay), 0});  // a difference, a multiply, an add
  } else {
    f.blocks.push_back({"causal rate estimate (derivative filter)", 6, 0});
  }
  // The controlled force once (1 multiply) and two static forces (5 each, + the smooth sign's division).
  f.blocks.push_back({"ER damper static force (x2) and controlled force", 1 + 2 * (5 + (smooth ? 1 : 0)),
                      (smooth ? 2 : 0) + (linear_duty ? 0 : 1)});
  f.blocks.push_back({"online damper model lag", 6, 0});
  // k_s z always (the body force of a coupled corner); the cubic, bump stops and u = F_s - k_s z if nonlinear.
  f.blocks.push_back({"spring force", 1 + (lpv.spring.nonlinear ? 4 + (lpv.spring.bump ? 3 : 0) : 0) + (lpv.spring.compensate ? 2 : 0), 0});
  int most_segments = 0;
  for (const int frozen : {0, 1}) {
    int count = 0;
    for (unsigned k = 0; k < lpv.segment_count; ++k) count += lpv.segments[k].frozen == frozen;
    most_segments = std::max(most_segments, count);
  }
  // interval rho (2), nearest-segment distances (1 per segment of one kind), weight (3 + 1 for 1 - w), input
  // change (3), per row: Phi n blends of 3 and n multiplies with n - 1 adds, Gamma and GammaRamp 3 blends of 3,
  // 3 multiplies, 2 adds each, 2 adds to combine; the low-pass (3).
  if (lpv.smooth) {
    // interval rho (2), nearest-segment distances, t (2), input change (2 or 3), per constant entry a multiply
    // and an add, per polynomial entry a multiply and an add per coefficient (the sums per power of t), per row
    // Horner on the sums (a multiply and an add per degree); the low-pass (3). A fused multiply-add counts 2.
    int constants = 0, quadratics = 0, degree = 1;
    for (unsigned r = 0; r < lpv.states; ++r) {
      const int c = lpv.row_varying[r] ? 0 : static_cast<int>(lpv.constant_columns);
      constants += c;
      quadratics += static_cast<int>(lpv.columns) - c;
    }
    for (unsigned k = 0; k < lpv.segment_count; ++k) {
      degree = std::max(degree, static_cast<int>(lpv.smooth_blocks[lpv.smooth_segments[k].block].degree));
    }
    f.blocks.push_back({"LPV observer update (compact schedule)",
                        2 + most_segments + 2 + (lpv.spring.compensate ? 3 : 2) + 2 * constants + 2 * (degree + 1) * quadratics +
                            2 * degree * n + 3,
                        0});
  } else {
    f.blocks.push_back({"LPV observer update", 2 + most_segments + 4 + 3 + n * ((5 * n - 1) + 2 * 14 + 2) + 3, 0});
  }
  // 1 - alpha_hat, the loss sum, the severity (3); the mismatch test the same on 1 - (2 - alpha_hat) (4).
  f.blocks.push_back({"fault alarm and verdict", 7, 0});
  return f;
}

std::string provenance(const Design& d, const Target& t, const FlopCount& flops, std::size_t table_bytes) {
  const io::GainsFile& g = *d.gains;
  std::ostringstream c;
  c << " * Generated by lpvfe codegen " << kVersion << " (" << t.real() << " precision) from the gains file\n"
    << " *   " << g.source << "\n"
    << " * Do not edit: regenerate it (lpvfe codegen --gains GAINS" << (t.single() ? " --float" : "") << " -o DIR).\n"
    << " * The code is the kernel, lpvfe_kernel.h and lpvfe_kernel.c, copied unchanged from the lpvfe library; this\n"
    << " * file holds only the design's data and the API.\n"
    << " *\n * Provenance of the gains file:\n"
    << " *   vehicle:   " << g.vehicle.name << " (vehicle file " << g.vehicle_file << ")\n"
    << " *   design:    " << io::toName(g.scheduling) << " schedule, " << io::toName(g.objective) << " objective, rho_max " << g.rho_max
    << " N, rho_eps " << g.rho_eps << " N,\n"
    << " *              decay rate " << g.decay_rate << " 1/s, max pole " << g.max_pole_magnitude << " rad/s, gamma_inf "
    << g.gamma_inf << " 1/m, trace_n " << g.trace_n << ",\n"
    << " *              road model " << io::toName(g.road_model) << " (" << g.road_parameter << " rad/s), solver " << g.solver_status << "\n"
    << " *   verified:  " << g.verification_points << " points, " << g.verification_failures_in_scope << " failures in scope\n"
    << " *   version:   written by lpvfe " << g.software_version << " on " << g.created << " (gains format "
    << io::kGainsFormatVersion << ")\n"
    << " *   sample time " << g.sample_time << " s: call lpvfe_observer_step once per sample, at exactly this rate.\n"
    << " *\n * Cost per step (worst case): " << flops.total() << " floating-point operations (+, -, *, /)";
  if (flops.mathCalls() > 0) c << " and " << flops.mathCalls() << " <math.h> calls";
  c << ":\n";
  for (const auto& b : flops.blocks) {
    c << " *   " << b.flops << "\t" << b.name << (b.math_calls ? " (+" + std::to_string(b.math_calls) + " math calls)" : "") << "\n";
  }
  c << " * Constant tables: " << table_bytes << " bytes (" << g.rho_grid.size() << " grid points, " << d.lpv().states << " states).\n";
  return c.str();
}

std::string configFile(const Design& d, const Target& t) {
  const lpvfe_lpv_design& lpv = d.lpv();
  std::ostringstream c;
  c << "/* lpvfe_config.h: the configuration of the lpvfe kernel (lpvfe_kernel.h) for the design in lpvfe_observer.c.\n"
    << " * Generated by lpvfe codegen " << kVersion << " from " << d.gains->source << "; regenerate it with the data. */\n"
    << "#ifndef LPVFE_CONFIG_H\n#define LPVFE_CONFIG_H\n\n"
    << "#define LPVFE_FLOAT " << (t.single() ? 1 : 0) << " /* lpvfe_real is " << t.real() << " */\n"
    << "#define LPVFE_USE_MATH " << (d.usesMath() ? 1 : 0)
    << (d.usesMath() ? " /* the damper model needs tanh or pow: link libm on a hosted target */\n"
                     : " /* no tanh or pow: exact sign, beta2 = 1 */\n")
    << "#define LPVFE_FMA " << (d.fused() ? 1 : 0)
    << (d.fused() ? " /* the sums of products as fmaf (<math.h>): one VFMA each where the compiler inlines it (GCC at\n"
                    " * -O1 and above for an FPU that has it, e.g. -mfpu=fpv4-sp-d16); elsewhere a call into libm (link -lm):\n"
                    " * docs/embedded.md. 0: a * b + c */\n"
                  : " /* a * b + c, as the library computes it */\n")
    << "#define LPVFE_MAX_STATES " << lpv.states << " /* this design's observer states */\n"
    << "#define LPVFE_MAX_RATE_WINDOW " << lpv.damper.rate.window << " /* samples of this design's rate estimate */\n"
    << "#define LPVFE_STATES " << lpv.states << " /* the state count fixed at compile time */\n"
    << "#define LPVFE_ALPHA_STATE " << lpv.alpha_index << " /* the alpha state fixed at compile time */\n"
    << "#define LPVFE_FIXED_RATE_WINDOW " << (lpv.damper.rate.centred ? 1 : 0) << " /* the window is LPVFE_MAX_RATE_WINDOW */\n"
    << "\n/* The kernel's features this design uses (1) or not (0: their code is left out). */\n"
    << "#define LPVFE_CENTRED_RATE " << (lpv.damper.rate.centred ? 1 : 0) << "\n"
    << "#define LPVFE_CAUSAL_RATE " << (lpv.damper.rate.centred ? 0 : 1) << "\n"
    << "#define LPVFE_MEASURED_RATE " << (d.options.measured_rate ? 1 : 0)
    << (d.options.measured_rate ? " /* has_z_def_dot = 1 honoured */\n"
                                : " /* a measured rate is ignored: has_z_def_dot and z_def_dot are not read */\n")
    << "#define LPVFE_NONLINEAR_SPRING " << (lpv.spring.nonlinear ? 1 : 0) << "\n"
    << "#define LPVFE_TABLE_SCHEDULE " << (lpv.smooth ? 0 : 1) << "\n"
    << "#define LPVFE_SMOOTH_SCHEDULE " << (lpv.smooth ? 1 : 0) << " /* the compact schedule (docs/embedded.md) */\n"
    << "#define LPVFE_SCHEDULE_MATRICES 0 /* the library's checks only */\n"
    << "#define LPVFE_FULL_API 0 /* only lpvfe_estimator_* callable: the parts are static, inlined once */\n";
  if (lpv.smooth) {
    unsigned varying_rows = 0;
    for (unsigned r = 0; r < lpv.states; ++r) varying_rows += lpv.row_varying[r] ? 1u : 0u;
    c << "#define LPVFE_SMOOTH_MAX_COLUMNS " << lpv.columns << "\n#define LPVFE_SMOOTH_COLUMNS " << lpv.columns
      << " /* of z */\n#define LPVFE_SMOOTH_CONSTANTS " << lpv.constant_columns << " /* constant columns */\n"
      << "#define LPVFE_SMOOTH_POSITIONS {";
    for (unsigned j = 0; j < lpv.columns; ++j) c << (j ? ", " : "") << static_cast<int>(lpv.column_position[j]) << "u";
    c << "} /* = lpvfe_column_position */\n#define LPVFE_SMOOTH_VARYING_ROWS " << (varying_rows > 0 ? 1 : 0)
      << " /* rows of polynomials only: " << varying_rows << " */\n";
  }
  c << "\n#endif /* LPVFE_CONFIG_H */\n";
  return c.str();
}

// A table of `count` reals from `values`, `per_entry` per grid point (the gains file's entry = point + 1).
std::string realTable(const std::string& name, const double* values, std::size_t count, std::size_t per_entry, std::size_t per_line,
                      const Target& t, const std::string& field, const std::string& unit) {
  std::ostringstream out;
  out << "static const lpvfe_real " << name << "[" << count << "] = { /* " << unit << " */";
  for (std::size_t k = 0; k < count; ++k) {
    if (per_entry > 1 && k % per_entry == 0) out << "\n  /* grid point " << k / per_entry << " */";
    out << (k % per_line == 0 ? "\n  " : " ") << t.lit(values[k], field + " entry " + std::to_string(k / per_entry + 1))
        << (k + 1 < count ? "," : "");
  }
  out << "\n};\n";
  return out.str();
}

std::string dataSource(const Design& d, const Target& t, const FlopCount& flops, std::size_t* table_bytes) {
  const io::GainsFile& g = *d.gains;
  const lpvfe_lpv_design& lpv = d.lpv();
  const lpvfe_damper_design& damper = lpv.damper;
  const lpvfe_rate_design& rate = damper.rate;
  const lpvfe_spring_design& spring = lpv.spring;
  const lpvfe_verdict_design& verdict = d.verdict.kernelDesign();
  const std::size_t n = lpv.states;
  std::ostringstream c;
  // The compact schedule needs only the segments' end points of the grid.
  std::vector<double> grid;
  std::vector<lpvfe_segment> segments;
  for (unsigned k = 0; k < lpv.segment_count; ++k) {
    lpvfe_segment s = lpv.segments[k];
    if (lpv.smooth) {
      grid.push_back(lpv.grid[s.first]);
      grid.push_back(lpv.grid[s.last]);
      s.first = static_cast<unsigned short>(2 * k);
      s.last = static_cast<unsigned short>(2 * k + 1);
    }
    segments.push_back(s);
  }
  if (!lpv.smooth) grid.assign(lpv.grid, lpv.grid + lpv.grid_points);
  const std::size_t points = grid.size();
  std::size_t blocks = 0, constants = 0, quadratics = 0;
  if (lpv.smooth) {
    for (unsigned k = 0; k < lpv.segment_count; ++k) blocks = std::max<std::size_t>(blocks, lpv.smooth_segments[k].block + 1u);
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t cc = lpv.row_varying[r] ? 0 : lpv.constant_columns;
      constants += cc;
      quadratics += lpv.columns - cc;
    }
    std::size_t reals = points + 2 * lpv.segment_count;
    for (std::size_t b = 0; b < blocks; ++b) {
      reals += (b == 0 || lpv.smooth_blocks[b].constant != lpv.smooth_blocks[0].constant ? constants : 0) +
               (lpv.smooth_blocks[b].degree + 1) * quadratics;
    }
    *table_bytes = t.realBytes() * reals + sizeof(lpvfe_segment) * lpv.segment_count + lpv.columns + n;
  } else {
    *table_bytes = t.realBytes() * points * (1 + n * (n + 6)) + sizeof(lpvfe_segment) * lpv.segment_count;
  }
  if (lpv.smooth) {
    c << "/* ---- The design's compact schedule, derived by the library (estimation::LpvObserver) from the gains file's\n"
      << " * [discrete] exact first-order hold at T = " << g.sample_time << " s (docs/embedded.md, \"The compact schedule\").\n"
      << " * x[k] = M(r) z, M = [Phi Gamma GammaRamp], z = [x[k-1]; v[k-1]; v[k] - v[k-1]], v = [z_def; zs_ddot"
      << (lpv.spring.compensate ? "; u" : "") << "], r the interval's\n"
      << " * mean rho. Per block: the constant entries, then c0, c1, c2 of c0 + t (c1 + t c2) per varying entry. */\n";
  } else {
    c << "/* ---- The design's tables: the gains file's [discrete] exact first-order hold at T = " << g.sample_time << " s.\n"
      << " * x[k] = Phi(r) x[k-1] + Gamma(r) v[k-1] + GammaRamp(r) (v[k] - v[k-1]), v = [z_def; zs_ddot; u], r the\n"
      << " * interval's mean rho, each matrix row-major per grid point, linear in rho between points of one segment. */\n";
  }
  c << realTable("lpvfe_rho_grid", grid.data(), points, 1, 6, t, "discrete.rho_grid", lpv.smooth ? "N: the segments' ends" : "N")
    << "\n/* Segments: grid index ranges [first, last]; frozen: the band |rho| < rho_eps where alpha is held. */\n"
    << "static const lpvfe_segment lpvfe_segments[" << lpv.segment_count << "] = {\n";
  for (unsigned k = 0; k < lpv.segment_count; ++k) {
    const lpvfe_segment& s = segments[k];
    c << "  {" << s.first << "u, " << s.last << "u, " << static_cast<int>(s.frozen) << "u}" << (k + 1 < lpv.segment_count ? "," : "")
      << " /* rho in [" << grid[s.first] << ", " << grid[s.last] << "] N */\n";
  }
  c << "};\n\n";
  if (lpv.smooth) {
    // constants shared by blocks (the same array in the library) are printed once
    std::vector<std::size_t> constant_of(blocks);
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::string name = std::to_string(b);
      constant_of[b] = b;
      for (std::size_t e = 0; e < b; ++e) {
        if (lpv.smooth_blocks[e].constant == lpv.smooth_blocks[b].constant) {
          constant_of[b] = constant_of[e];
          break;
        }
      }
      if (constants > 0 && constant_of[b] == b) {
        c << realTable("lpvfe_constant_" + name, lpv.smooth_blocks[b].constant, constants, 1, lpv.constant_columns, t,
                       "compact schedule", "block " + name + ": the constant entries, per row");
      }
      const unsigned degree = lpv.smooth_blocks[b].degree;
      c << realTable("lpvfe_varying_" + name, lpv.smooth_blocks[b].varying, (degree + 1) * quadratics, 1, 2 * (degree + 1), t,
                     "compact schedule", "block " + name + (degree == 2 ? ": c0, c1, c2" : ": c0, c1") + " per varying entry");
    }
    c << "static const lpvfe_smooth_block lpvfe_smooth_blocks[" << blocks << "] = {";
    for (std::size_t b = 0; b < blocks; ++b) {
      c << (b ? ", " : "") << "{" << (constants > 0 ? "lpvfe_constant_" + std::to_string(constant_of[b]) : std::string("0"))
        << ", lpvfe_varying_" << b << ", " << lpv.smooth_blocks[b].degree << "u}";
    }
    c << "};\n/* Per segment: its block, mirrored (M(-r) = S M(r) diag(S, I)), centre (N) and scale (1/N) of t. */\n"
      << "static const lpvfe_smooth_segment lpvfe_smooth_segments[" << lpv.segment_count << "] = {\n";
    for (unsigned k = 0; k < lpv.segment_count; ++k) {
      const lpvfe_smooth_segment& s = lpv.smooth_segments[k];
      c << "  {" << static_cast<int>(s.block) << "u, " << static_cast<int>(s.mirror) << "u, " << t.lit(s.centre) << ", " << t.lit(s.scale)
        << "}" << (k + 1 < lpv.segment_count ? "," : "") << "\n";
    }
    c << "};\n/* Where each column of z goes, the constant ones first; rows of 1 hold only quadratics. */\n"
      << "static const unsigned char lpvfe_column_position[" << lpv.columns << "] = {";
    for (unsigned j = 0; j < lpv.columns; ++j) c << (j ? ", " : "") << static_cast<int>(lpv.column_position[j]) << "u";
    c << "};\nstatic const unsigned char lpvfe_row_varying[" << n << "] = {";
    for (unsigned r = 0; r < n; ++r) c << (r ? ", " : "") << static_cast<int>(lpv.row_varying[r]) << "u";
    c << "};\n\n";
  } else {
    c << realTable("lpvfe_phi", lpv.phi, points * n * n, n * n, n, t, "discrete.phi", "Phi, 1 and s per unit state")
      << realTable("lpvfe_gamma", lpv.gamma, points * n * 3, n * 3, 3, t, "discrete.gamma", "Gamma: columns z_def m, zs_ddot m/s^2, u N")
      << realTable("lpvfe_gamma_ramp", lpv.gamma_ramp, points * n * 3, n * 3, 3, t, "discrete.gamma_ramp", "GammaRamp: the same columns")
      << "\n";
  }
  const auto lit = [&t](double v, const char* field) { return t.lit(v, field); };
  c << "/* ---- Every constant of the estimator, as the library derives it (estimation::LpvObserver, FaultVerdict). */\n"
    << "static const lpvfe_estimator_design lpvfe_design = {\n"
    << "  .lpv = {\n"
    << "    .damper = { /* ER damper, eq 13, and its lag tau = " << g.vehicle.damper.tau << " s */\n"
    << "      .k_nom = " << lit(damper.k_nom, "damper.k_nom") << ", /* N/m */\n"
    << "      .c_nom = " << lit(damper.c_nom, "damper.c_nom") << ", /* N.s/m */\n"
    << "      .beta1 = " << lit(damper.beta1, "damper.beta1") << ", /* N */\n"
    << "      .beta2 = " << lit(damper.beta2, "damper.beta2") << ",\n"
    << "      .limited = " << damper.limited << ",\n"
    << "      .force_max = " << lit(damper.limited ? damper.force_max : 0.0, "damper.force_max") << ", /* N */\n"
    << "      .sign_velocity = " << lit(damper.sign_velocity, "damper.smooth_sign_velocity") << ", /* m/s: 0 exact sign */\n"
    << "      .decay = " << lit(damper.decay, "damper lag") << ", /* e^{-T/tau} */\n"
    << "      .one_minus_decay = " << lit(damper.one_minus_decay, "damper lag") << ",\n"
    << "      .ramp_gain = " << lit(damper.ramp_gain, "damper lag") << ", /* 1 - (tau/T)(1 - e^{-T/tau}) */\n"
    << "      .rate = { /* " << (rate.centred ? "centred cubic fit (Savitzky-Golay)" : "causal Tustin filter") << " */\n"
    << "        .centred = " << rate.centred << ",\n        .window = " << rate.window << "u, /* samples */\n"
    << "        .delay = " << rate.delay << "u, /* samples */\n        .coefficients = {";
  for (unsigned j = 0; j <= rate.delay; ++j) c << (j ? ", " : "") << lit(rate.coefficients[j], "rate coefficient");
  c << "}, /* c_0 .. c_h, (m/s)/m */\n"
    << "        .filter = {" << lit(rate.filter.b0, "filter b0") << ", " << lit(rate.filter.a1, "filter a1") << ", "
    << lit(rate.filter.a2, "filter a2") << "}\n      }\n    },\n"
    << "    .spring = { /* F_s = k_s z + k_s3 z^3 + bump stops; u = F_s - k_s z_def when compensated */\n"
    << "      .k_s = " << lit(spring.k_s, "vehicle.k_s") << ", /* N/m */\n"
    << "      .k_s3 = " << lit(spring.k_s3, "vehicle.k_s3") << ", /* N/m^3 */\n"
    << "      .bump = " << spring.bump << ",\n"
    << "      .bump_stop_gap = " << lit(spring.bump_stop_gap, "vehicle.bump_stop_gap") << ", /* m */\n"
    << "      .bump_stop_k = " << lit(spring.bump_stop_k, "vehicle.bump_stop_k") << ", /* N/m */\n"
    << "      .nonlinear = " << spring.nonlinear << ",\n      .compensate = " << spring.compensate << "\n    },\n"
    << "    .states = " << lpv.states << "u,\n    .alpha_index = " << lpv.alpha_index << "u,\n"
    << "    .grid_points = " << points << "u,\n    .grid = lpvfe_rho_grid,\n"
    << "    .segment_count = " << lpv.segment_count << "u,\n    .segments = lpvfe_segments,\n"
    << (lpv.smooth ? std::string("    .phi = 0,\n    .gamma = 0,\n    .gamma_ramp = 0,\n    .smooth = 1,\n    .columns = ") +
                         std::to_string(lpv.columns) + "u,\n    .constant_columns = " + std::to_string(lpv.constant_columns) +
                         "u,\n    .column_position = lpvfe_column_position,\n    .row_varying = lpvfe_row_varying,\n"
                         "    .smooth_segments = lpvfe_smooth_segments,\n    .smooth_blocks = lpvfe_smooth_blocks,\n"
                   : std::string("    .phi = lpvfe_phi,\n    .gamma = lpvfe_gamma,\n    .gamma_ramp = lpvfe_gamma_ramp,\n    .smooth = 0,\n"))
    << "    .rho_max = " << lit(lpv.rho_max, "design.rho_max") << ", /* N */\n"
    << "    .rho_eps = " << lit(lpv.rho_eps, "design.rho_eps") << ", /* N: alpha held for |rho| < rho_eps (banded) */\n"
    << "    .banded = " << lpv.banded << ", /* " << io::toName(g.scheduling) << " schedule */\n"
    << "    .rate_freeze = " << lit(lpv.rate_freeze, "rate hold") << ", /* m/s: alpha held for |z_def_dot| below ("
    << d.options.observer.rate_uncertainty_factor << " x the rate's noise std) */\n"
    << "    .output_decay = " << lit(lpv.output_decay, "output low-pass") << ", /* e^{-T/" << d.options.observer.output_time_constant
    << " s} */\n"
    << "    .output_gain = " << lit(lpv.output_gain, "output low-pass") << ",\n"
    << "    .alpha_initial = " << lit(lpv.alpha_initial, "alpha_initial") << ",\n"
    << "    .alpha_min = " << lit(lpv.alpha_min, "alpha bounds") << ",\n"
    << "    .alpha_max = " << lit(lpv.alpha_max, "alpha bounds") << " /* alpha projected onto [alpha_min, alpha_max] */\n  },\n"
    << "  .verdict = { /* fault alarm: loss 1 - alpha_hat > " << d.options.alarm.threshold << " for " << d.options.alarm.persistence
    << " s, gate " << d.options.alarm.min_excited_fraction << " of " << d.options.alarm.excitation_window << " s */\n"
    << "    .gate = {" << verdict.gate.window << "u, " << verdict.gate.min_excited << "u}, /* samples: window, least excited */\n"
    << "    .loss = {" << verdict.loss.persistence << "u, " << lit(verdict.loss.threshold, "alarm threshold") << ", "
    << lit(verdict.loss.clear, "alarm threshold") << "}, /* persistence samples, threshold, clear */\n"
    << "    .excess = {" << verdict.excess.persistence << "u, " << lit(verdict.excess.threshold, "mismatch threshold") << ", "
    << lit(verdict.excess.clear, "mismatch threshold") << "} /* the mismatch test on 1 - (2 - alpha_hat) */\n"
    << "  }\n};\n\n";
  std::ostringstream out;
  out << "/* lpvfe_observer.c: the data of the lpvfe LPV fault estimator for ER dampers, and its API.\n"
      << provenance(d, t, flops, *table_bytes) << " */\n"
      << "#include \"lpvfe_observer.h\"\n\n" << c.str()
      << R"(/* ---- Public API: the kernel's estimator (the observer, then the verdict on its output) on this design. */
void lpvfe_observer_init(lpvfe_observer *observer) { lpvfe_observer_reset(observer); }

void lpvfe_observer_reset(lpvfe_observer *observer) { lpvfe_estimator_reset(&lpvfe_design, &observer->kernel); }

void lpvfe_observer_step(lpvfe_observer *observer, const lpvfe_observer_input *input, lpvfe_observer_output *output)
{
  lpvfe_estimator_step(&lpvfe_design, &observer->kernel, observer->excited, input, output);
}
)";
  return out.str();
}

std::string apiHeader(const Design& d, const Target& t, const FlopCount& flops, std::size_t table_bytes) {
  const io::GainsFile& g = *d.gains;
  const lpvfe_lpv_design& lpv = d.lpv();
  std::ostringstream h;
  h << "/* lpvfe_observer.h: the lpvfe LPV fault estimator for ER dampers, as dependency-free C99.\n"
    << provenance(d, t, flops, table_bytes)
    << " *\n * Use (docs/embedded.md):\n"
    << " *   static lpvfe_observer obs;             the caller owns the state (static, stack or a member)\n"
    << " *   lpvfe_observer_init(&obs);             once; lpvfe_observer_reset(&obs) restarts from alpha_hat = 1\n"
    << " *   every T: in.z_def = ...; in.zs_ddot = ...; in.d_c = ...; in.has_z_def_dot = 0;\n"
    << " *            lpvfe_observer_step(&obs, &in, &out);   out.alpha_hat, out.alarm_active, ...\n"
    << " * Inputs (SI): z_def m, zs_ddot m/s^2, d_c a fraction in [0, 1], z_def_dot m/s (lpvfe_kernel.h, lpvfe_input).\n"
    << " * The outputs of a step are those of the sample LPVFE_OBSERVER_DELAY steps earlier (the centred rate estimate).\n"
    << " * Inputs must be finite: hold the previous sample when a sensor sample is lost.\n"
    << (d.options.measured_rate ? " * A measured rate (has_z_def_dot = 1) is used.\n"
                                : " * has_z_def_dot and z_def_dot are ignored: the rate is always estimated (regenerate with\n"
                                  " * lpvfe codegen --measured-rate to pass a measured one).\n")
    << " * Files: lpvfe_observer.h/.c (this design), lpvfe_kernel.h/.c (the code), lpvfe_config.h; compile both .c files.\n"
    << " * Dependencies: "
    << (d.usesMath() ? std::string("<math.h> (tanh or pow: the damper model's smooth sign or beta2 != 1") + (d.fused() ? "; fmaf)" : ")")
                     : d.fused() ? std::string("<math.h> for fmaf (LPVFE_FMA): GCC inlines it as one instruction for an FPU\n"
                                               " *   with fused multiply-add (-O1 and up, e.g. the Cortex-M4F's); elsewhere it is libm's (link -lm)")
                                 : std::string("none"))
    << "; no malloc, no global state.\n */\n"
    << "#ifndef LPVFE_OBSERVER_H\n#define LPVFE_OBSERVER_H\n\n#include \"lpvfe_kernel.h\"\n\n"
    << "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n"
    << "#define LPVFE_OBSERVER_SAMPLE_TIME " << t.lit(g.sample_time) << " /* s */\n"
    << "#define LPVFE_OBSERVER_STATES " << lpv.states << "\n#define LPVFE_ALPHA_INDEX " << lpv.alpha_index << "\n"
    << "#define LPVFE_OBSERVER_DELAY " << lpv.damper.rate.delay
    << " /* samples: each step's outputs are those of the sample this many steps ago */\n"
    << "#define LPVFE_OBSERVER_FLOPS_PER_STEP " << flops.total() << "\n"
    << "#define LPVFE_OBSERVER_USES_MATH_H " << (d.usesMath() || d.fused() ? 1 : 0) << "\n"
    << "#define LPVFE_ALARM_WINDOW " << d.verdict.kernelDesign().gate.window << "u /* samples: the excitation window */\n\n"
    << R"(typedef lpvfe_input lpvfe_observer_input;   /* one sample of the sensors (lpvfe_kernel.h) */
typedef lpvfe_output lpvfe_observer_output; /* the estimate after the sample (lpvfe_kernel.h) */

/* The whole estimator's state: the caller owns it; no function keeps any other state. */
typedef struct {
  lpvfe_estimator_state kernel;
  unsigned char excited[(LPVFE_ALARM_WINDOW + 7u) / 8u]; /* the excitation window, a bit per sample */
} lpvfe_observer;

/* Sets the state to its initial value (at rest, alpha_hat = 1). Nothing to allocate: same as reset. */
void lpvfe_observer_init(lpvfe_observer *observer);
/* Back to the initial state: the next step is as after init. */
void lpvfe_observer_reset(lpvfe_observer *observer);
/* One sample: call exactly every LPVFE_OBSERVER_SAMPLE_TIME seconds. */
void lpvfe_observer_step(lpvfe_observer *observer, const lpvfe_observer_input *input, lpvfe_observer_output *output);

#ifdef __cplusplus
}
#endif

#endif /* LPVFE_OBSERVER_H */
)";
  return h.str();
}

}  // namespace

std::vector<std::pair<std::string, const std::string*>> GeneratedObserver::files() const {
  return {{kKernelHeaderName, &kernel_header}, {kKernelSourceName, &kernel_source}, {kConfigName, &config},
          {kHeaderName, &header}, {kSourceName, &source}};
}

GeneratedObserver generateObserver(const io::GainsFile& gains, const CodegenOptions& options) {
  const std::unique_ptr<Design> d = makeDesign(gains, options);
  const Target t(options.precision, gains.source);
  GeneratedObserver out;
  out.flops = countFlops(*d);
  out.needs_math_library = d->usesMath() || d->fused();
  out.source = dataSource(*d, t, out.flops, &out.table_bytes);
  out.header = apiHeader(*d, t, out.flops, out.table_bytes);
  out.config = configFile(*d, t);
  out.kernel_header = embedded(k_lpvfe_kernel_h, sizeof k_lpvfe_kernel_h);
  out.kernel_source = embedded(k_lpvfe_kernel_c, sizeof k_lpvfe_kernel_c);
  return out;
}

void writeObserver(const GeneratedObserver& generated, const std::string& directory) {
  const std::filesystem::path dir(directory);
  if (!std::filesystem::is_directory(dir)) {
    throw InputError("output directory '" + directory + "' does not exist or is not a directory");
  }
  std::vector<std::string> written;
  try {
    for (const auto& [name, text] : generated.files()) {
      const std::string path = (dir / name).string();
      io::writeFileAtomically(path, [&](std::ostream& out) { out << *text; });
      written.push_back(path);
    }
  } catch (...) {
    std::error_code ignored;
    for (const std::string& path : written) std::filesystem::remove(path, ignored);
    throw;
  }
}

}  // namespace lpvfe::codegen
