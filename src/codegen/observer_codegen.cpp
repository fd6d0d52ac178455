#include "lpvfe/codegen/observer_codegen.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "lpvfe/error.h"
#include "lpvfe/estimation/derivative_filter.h"
#include "lpvfe/estimation/rate_estimator.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/version.h"

// The generator, one function per library class it transliterates (keep them in step with the classes):
//   generateDerivativeFilter   estimation::DerivativeFilter        (derivative_filter.cpp; the causal rate)
//   generateRateEstimator      estimation::RateEstimator           (rate_estimator.cpp: centred or causal)
//   generateErDamper           vehicle::ErDamper                   (er_damper.cpp: sign, static force)
//   generateOnlineDamperModel  estimation::OnlineDamperModel       (online_damper_model.cpp)
//   generateSpring             vehicle::springForce                (corner_forces.cpp)
//   generateLpvObserver        estimation::LpvObserver             (lpv_observer.cpp: tables, interpolate, step)
//   generateFaultAlarm         estimation::FaultAlarm              (fault_alarm.cpp): the alarm and the
//                              verdict's mismatch test on one excitation ring (fault_verdict.cpp)
//   generateApi                sim::runEstimators' per-sample loop (the observer, then the alarm on its output)
// Each returns the state struct it adds to the header, its code for the .c file and its flop count. The
// constants derived from the gains file (filter coefficients, e^{-T/tau}, ...) are computed here with the
// library's own expressions, so they are the same doubles.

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

struct Part {
  std::string state;  // typedef of the class's state struct, for the header ("" if none)
  std::string code;   // constants and functions for the .c file
  FlopCount::Block flops;
};

// Everything the generated code needs from the gains file and the options, derived once.
struct Design {
  const io::GainsFile* gains = nullptr;
  CodegenOptions options;
  int n = 0;
  bool banded = false;
  struct Segment {
    std::size_t first = 0, last = 0;
    bool frozen = false;
  };
  std::vector<Segment> segments;
  double rate_freeze = 0.0, output_decay = 0.0;
  int delay = 0;  // samples (the rate estimator's)
};

// ---------------------------------------------------------------------------------------------------------
// estimation::DerivativeFilter: Tustin, direct form I on z_k - z_{k-2} (the causal rate estimate).
Part generateDerivativeFilter(const Design& d, const Target& t) {
  estimation::DerivativeFilterOptions f = d.options.observer.rate.causal;
  f.sample_time = d.gains->sample_time;  // as RateEstimator does
  const double T = f.sample_time;
  const double wc = 2.0 * std::numbers::pi * f.cutoff_hz;
  const double K = 2.0 / T;
  const double a0 = K * K + 2.0 * f.zeta * wc * K + wc * wc;
  const double b0 = wc * wc * K / a0;
  const double a1 = 2.0 * (wc * wc - K * K) / a0;
  const double a2 = (K * K - 2.0 * f.zeta * wc * K + wc * wc) / a0;
  Part p;
  p.state = R"(/* estimation::DerivativeFilter: the inputs and outputs of the two previous samples. */
typedef struct {
  lpvfe_real x1, x2; /* m: z_def at k-1, k-2 */
  lpvfe_real y1, y2; /* m/s: rate at k-1, k-2 */
  int initialised;
} lpvfe_derivative_filter;
)";
  std::ostringstream c;
  c << "/* ---- Derivative filter (estimation/derivative_filter.h) ----------------------------------------------\n"
    << " * z_def (m) -> rate (m/s): H(s) = s wc^2 / (s^2 + 2 zeta wc s + wc^2), cutoff " << f.cutoff_hz << " Hz, zeta "
    << f.zeta << ",\n"
    << " * Tustin without prewarping at T = " << T << " s: H(z) = b0 (1 - z^-2) / (1 + a1 z^-1 + a2 z^-2).\n"
    << " * Direct form I on z_k - z_{k-2}, so a static deflection offset cancels exactly. */\n"
    << "static const lpvfe_real lpvfe_filter_b0 = " << t.lit(b0) << "; /* 1/s */\n"
    << "static const lpvfe_real lpvfe_filter_a1 = " << t.lit(a1) << ";\n"
    << "static const lpvfe_real lpvfe_filter_a2 = " << t.lit(a2) << ";\n\n"
    << R"(static void lpvfe_filter_reset(lpvfe_derivative_filter *f)
{
  f->x1 = f->x2 = f->y1 = f->y2 = )" << t.lit(0.0) << R"(;
  f->initialised = 0;
}

/* At rest on the first sample (output 0), as DerivativeFilter::step without a prior reset(z0). */
static lpvfe_real lpvfe_filter_step(lpvfe_derivative_filter *f, lpvfe_real z)
{
  lpvfe_real y;
  if (!f->initialised) {
    f->x1 = f->x2 = z;
    f->y1 = f->y2 = )" << t.lit(0.0) << R"(;
    f->initialised = 1;
  }
  y = lpvfe_filter_b0 * (z - f->x2) - lpvfe_filter_a1 * f->y1 - lpvfe_filter_a2 * f->y2;
  f->x2 = f->x1;
  f->x1 = z;
  f->y2 = f->y1;
  f->y1 = y;
  return y;
}

)";
  p.code = c.str();
  p.flops = {"derivative filter", 6, 0};
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// estimation::RateEstimator: the sample the rest of the step uses (k - delay) with its deflection rate.
Part generateRateEstimator(const Design& d, const Target& t) {
  const estimation::RateEstimator rate(d.options.observer.rate, d.gains->sample_time);
  const bool centred = d.options.observer.rate.method == estimation::RateOptions::Method::kCentred;
  Part p;
  std::ostringstream c;
  c << "/* ---- Rate estimator (estimation/rate_estimator.h) -------------------------------------------------------\n";
  if (centred) {
    p.state = "/* estimation::RateEstimator (centred): the last LPVFE_RATE_WINDOW raw samples and the aligned one. */\n"
              "#define LPVFE_RATE_WINDOW " + std::to_string(rate.window()) + "u\ntypedef struct {\n"
              "  lpvfe_observer_input ring[LPVFE_RATE_WINDOW];\n  unsigned newest;\n  int started;\n"
              "  lpvfe_observer_input aligned; /* sample k - LPVFE_OBSERVER_DELAY, its z_def_dot filled in */\n"
              "} lpvfe_rate_estimator;\n";
    c << " * Centred: the slope of a cubic least-squares fit to the " << rate.window() << " samples centred on k - "
      << rate.delay() << " (Savitzky-Golay),\n"
      << " * v[k - h] = sum_{j=1..h} c_j (z[k - h + j] - z[k - h - j]); exact for cubics, zero phase, exactly 0 for a\n"
      << " * constant, a delay of h = " << rate.delay() << " samples. The aligned sample keeps its measured rate when it has one. */\n"
      << "static const lpvfe_real lpvfe_rate_coefficients[LPVFE_OBSERVER_DELAY + 1] = { /* c_0 = 0, c_1 .. c_h, (m/s)/m */";
    for (int j = 0; j <= rate.delay(); ++j) {
      c << (j == 0 ? "\n  " : ",\n  ") << t.lit(rate.coefficient(j));
    }
    c << "\n};\n\n"
      << "static void lpvfe_rate_reset(lpvfe_rate_estimator *e)\n{\n  e->started = 0;\n  e->newest = 0;\n}\n\n"
      << R"(/* Raw sample k in, aligned sample k - LPVFE_OBSERVER_DELAY out (at rest on the first sample before the window fills). */
static const lpvfe_observer_input *lpvfe_rate_step(lpvfe_rate_estimator *e, const lpvfe_observer_input *raw)
{
  unsigned i, j, centre;
  lpvfe_real rate = )" << t.lit(0.0) << R"(;
  if (!e->started) {
    for (i = 0; i < LPVFE_RATE_WINDOW; ++i) e->ring[i] = *raw;
    e->started = 1;
  }
  e->newest = (e->newest + 1u) % LPVFE_RATE_WINDOW;
  e->ring[e->newest] = *raw;
  centre = (e->newest + LPVFE_RATE_WINDOW - LPVFE_OBSERVER_DELAY) % LPVFE_RATE_WINDOW; /* sample k - h */
  for (j = 1u; j <= LPVFE_OBSERVER_DELAY; ++j) {
    rate += lpvfe_rate_coefficients[j] *
            (e->ring[(centre + j) % LPVFE_RATE_WINDOW].z_def - e->ring[(centre + LPVFE_RATE_WINDOW - j) % LPVFE_RATE_WINDOW].z_def);
  }
  e->aligned = e->ring[centre];
  if (!e->aligned.has_z_def_dot) e->aligned.z_def_dot = rate;
  return &e->aligned;
}

)";
    p.flops = {"centred rate estimate", 3 * rate.delay(), 0};
  } else {
    p.state = "/* estimation::RateEstimator (causal): the Tustin filter and the aligned (= raw) sample. */\n"
              "typedef struct {\n  lpvfe_derivative_filter filter;\n  lpvfe_observer_input aligned;\n} lpvfe_rate_estimator;\n";
    c << " * Causal: the Tustin derivative filter, no delay; the sample keeps its measured rate when it has one. */\n"
      << R"(static void lpvfe_rate_reset(lpvfe_rate_estimator *e) { lpvfe_filter_reset(&e->filter); }

static const lpvfe_observer_input *lpvfe_rate_step(lpvfe_rate_estimator *e, const lpvfe_observer_input *raw)
{
  const lpvfe_real filtered = lpvfe_filter_step(&e->filter, raw->z_def); /* runs even when a rate is given */
  e->aligned = *raw;
  if (!raw->has_z_def_dot) e->aligned.z_def_dot = filtered;
  return &e->aligned;
}

)";
    p.flops = {"causal rate estimate", 0, 0};  // the filter's block counts its flops
  }
  p.code = c.str();
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// vehicle::ErDamper: sign() and saturatedStaticForce() (eq 13 clipped at +-force_max).
Part generateErDamper(const Design& d, const Target& t) {
  const vehicle::DamperParameters& damper = d.gains->vehicle.damper;
  const bool smooth = damper.smooth_sign_velocity > 0.0;
  const bool linear_duty = damper.beta2 == 1.0;  // pow(d_c, 1) == d_c exactly
  std::ostringstream c;
  c << "/* ---- ER damper static force (vehicle/er_damper.h, eq 13 of the paper) ----------------------------------\n"
    << " * k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 sign(z_def_dot), clipped at +-force_max; N.\n"
    << " * sign: " << (smooth ? "smooth, tanh(v / smooth_sign_velocity)" : "exact") << ". d_c is clamped to [0, 1] (the library refuses\n"
    << " * a duty outside it). */\n"
    << "static const lpvfe_real lpvfe_damper_k_nom = " << t.lit(damper.k_nom, "damper.k_nom") << "; /* N/m */\n"
    << "static const lpvfe_real lpvfe_damper_c_nom = " << t.lit(damper.c_nom, "damper.c_nom") << "; /* N.s/m */\n"
    << "static const lpvfe_real lpvfe_damper_beta1 = " << t.lit(damper.beta1, "damper.beta1") << "; /* N */\n";
  if (!linear_duty) c << "static const lpvfe_real lpvfe_damper_beta2 = " << t.lit(damper.beta2, "damper.beta2") << ";\n";
  const bool limited = std::isfinite(damper.force_max);  // +inf: a damper without a force limit
  if (limited) c << "static const lpvfe_real lpvfe_damper_force_max = " << t.lit(damper.force_max, "damper.force_max") << "; /* N */\n";
  if (smooth) {
    c << "static const lpvfe_real lpvfe_damper_sign_velocity = " << t.lit(damper.smooth_sign_velocity, "damper.smooth_sign_velocity")
      << "; /* m/s */\n";
  }
  c << "\nstatic lpvfe_real lpvfe_damper_sign(lpvfe_real z_def_dot)\n{\n";
  if (smooth) {
    c << "  return " << t.math("tanh") << "(z_def_dot / lpvfe_damper_sign_velocity);\n}\n\n";
  } else {
    c << "  return (lpvfe_real)((z_def_dot > " << t.lit(0.0) << ") - (z_def_dot < " << t.lit(0.0) << "));\n}\n\n";
  }
  c << "/* beta1 d_c^beta2, N */\nstatic lpvfe_real lpvfe_damper_controlled_force(lpvfe_real d_c)\n{\n"
    << "  const lpvfe_real duty = lpvfe_clamp(d_c, " << t.lit(0.0) << ", " << t.lit(1.0) << ");\n";
  if (linear_duty) {
    c << "  return lpvfe_damper_beta1 * duty; /* beta2 = 1 */\n}\n\n";
  } else {
    c << "  return lpvfe_damper_beta1 * " << t.math("pow") << "(duty, lpvfe_damper_beta2);\n}\n\n";
  }
  c << R"(/* `controlled` = lpvfe_damper_controlled_force(d_c), computed once per sample by the caller. */
static lpvfe_real lpvfe_damper_saturated_static_force(lpvfe_real z_def, lpvfe_real z_def_dot, lpvfe_real controlled)
{
  const lpvfe_real force =
      lpvfe_damper_k_nom * z_def + lpvfe_damper_c_nom * z_def_dot + controlled * lpvfe_damper_sign(z_def_dot);
)" << (limited ? "  return lpvfe_clamp(force, -lpvfe_damper_force_max, lpvfe_damper_force_max);\n"
               : "  return force; /* the damper has no force limit */\n")
    << "}\n\n";
  Part p;
  p.code = c.str();
  // Per sample: the controlled force once (1 multiply) and two static forces (5 each, + the smooth sign's
  // division each); the static forces are counted here, the lag in generateOnlineDamperModel.
  p.flops = {"ER damper static force (x2) and controlled force", 1 + 2 * (5 + (smooth ? 1 : 0)),
             (smooth ? 2 : 0) + (linear_duty ? 0 : 1)};
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// estimation::OnlineDamperModel: the rate estimator's aligned sample, then the lag tau F' + F = F_static
// discretised for F_static linear over the sample.
Part generateOnlineDamperModel(const Design& d, const Target& t) {
  const double T = d.gains->sample_time;
  const double tau = d.gains->vehicle.damper.tau;
  const double decay = std::exp(-T / tau);
  const double ramp_gain = 1.0 - tau / T * (1.0 - decay);
  Part p;
  p.state = R"(/* estimation::OnlineDamperModel: the damper force F_ER and the previous sample's inputs. */
typedef struct {
  lpvfe_rate_estimator rate;
  lpvfe_real force; /* N: F_ER[k] = rho before saturation */
  int started;
  lpvfe_real previous_z_def, previous_rate, previous_duty; /* m, m/s, fraction */
} lpvfe_damper_model;
)";
  std::ostringstream c;
  c << "/* ---- Online damper model (estimation/online_damper_model.h) ----------------------------------------------\n"
    << " * F[k] = a F[k-1] + (1 - a) S0 + (S1 - S0) (1 - (tau/T)(1 - a)), a = e^{-T/tau}, tau = " << tau << " s,\n"
    << " * S0, S1 the saturated static forces at t[k-1] and t[k], both with the duty of the interval d_c[k-1]. */\n"
    << "static const lpvfe_real lpvfe_damper_decay = " << t.lit(decay) << "; /* e^{-T/tau} */\n"
    << "static const lpvfe_real lpvfe_damper_one_minus_decay = " << t.lit(1.0 - decay) << ";\n"
    << "static const lpvfe_real lpvfe_damper_ramp_gain = " << t.lit(ramp_gain) << "; /* 1 - (tau/T)(1 - a) */\n\n"
    << R"(static void lpvfe_damper_model_reset(lpvfe_damper_model *m)
{
  lpvfe_rate_reset(&m->rate);
  m->force = )" << t.lit(0.0) << R"(;
  m->started = 0;
  m->previous_z_def = m->previous_rate = m->previous_duty = )" << t.lit(0.0) << R"(;
}

/* Feeds raw sample k; returns rho = F_ER (N) of the aligned sample m->rate.aligned, whose z_def_dot is the
 * rate used. */
static lpvfe_real lpvfe_damper_model_step(lpvfe_damper_model *m, const lpvfe_observer_input *raw)
{
  const lpvfe_observer_input *in = lpvfe_rate_step(&m->rate, raw);
  const lpvfe_real rate = in->z_def_dot;
  if (m->started) {
    const lpvfe_real controlled = lpvfe_damper_controlled_force(m->previous_duty);
    const lpvfe_real start = lpvfe_damper_saturated_static_force(m->previous_z_def, m->previous_rate, controlled);
    const lpvfe_real end = lpvfe_damper_saturated_static_force(in->z_def, rate, controlled);
    m->force = lpvfe_damper_decay * m->force + lpvfe_damper_one_minus_decay * start + (end - start) * lpvfe_damper_ramp_gain;
  }
  m->started = 1;
  m->previous_z_def = in->z_def;
  m->previous_rate = rate;
  m->previous_duty = in->d_c;
  return m->force;
}

)";
  p.code = c.str();
  p.flops = {"online damper model lag", 6, 0};
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// vehicle::springForce minus its linear part k_s z_def: the known force u the observer compensates.
Part generateSpring(const Design& d, const Target& t) {
  const vehicle::VehicleParameters& v = d.gains->vehicle;
  const vehicle::SpringNonlinearity& s = v.spring;
  const std::string field = d.gains->source + ": [vehicle] ";
  for (const auto& [name, value] : {std::pair{"k_s3", s.k_s3}, {"bump_stop_gap", s.bump_stop_gap}, {"bump_stop_k", s.bump_stop_k}}) {
    if (!std::isfinite(value) || value < 0.0) {
      throw InputError(field + name + " = " + std::to_string(value) +
                       ": the generator knows the spring k_s z + k_s3 z^3 + bump stops with finite k_s3, gap, k >= 0");
    }
  }
  const bool bump = s.bump_stop_gap > 0.0 && s.bump_stop_k > 0.0;  // as in springForce
  const bool compensate = d.options.observer.compensate_spring && !s.is_linear();
  std::ostringstream c;
  c << "/* ---- Known spring force (vehicle/corner_forces.h springForce, minus k_s z_def) --------------------------\n"
    << " * The observer's model has the linear spring k_s; the rest of F_s(z_def) enters as a known force u (N),\n"
    << " * where the damper force acts. This vehicle: ";
  Part p;
  if (!compensate) {
    c << (s.is_linear() ? "a linear spring, u = 0." : "not compensated (compensate_spring off), u = 0.") << " */\n"
      << "static lpvfe_real lpvfe_known_spring_force(lpvfe_real z_def)\n{\n  (void)z_def;\n  return " << t.lit(0.0) << ";\n}\n\n";
    p.code = c.str();
    p.flops = {"known spring force", 0, 0};
    return p;
  }
  c << "F_s = k_s z + k_s3 z^3" << (bump ? " + bump stops beyond +-gap" : "") << ". */\n"
    << "static const lpvfe_real lpvfe_spring_k_s = " << t.lit(v.corner.k_s, "vehicle.k_s") << "; /* N/m */\n"
    << "static const lpvfe_real lpvfe_spring_k_s3 = " << t.lit(s.k_s3, "vehicle.k_s3") << "; /* N/m^3 */\n";
  if (bump) {
    c << "static const lpvfe_real lpvfe_spring_bump_stop_gap = " << t.lit(s.bump_stop_gap, "vehicle.bump_stop_gap") << "; /* m */\n"
      << "static const lpvfe_real lpvfe_spring_bump_stop_k = " << t.lit(s.bump_stop_k, "vehicle.bump_stop_k") << "; /* N/m */\n";
  }
  c << "\nstatic lpvfe_real lpvfe_known_spring_force(lpvfe_real z_def)\n{\n"
    << "  lpvfe_real force = lpvfe_spring_k_s * z_def + lpvfe_spring_k_s3 * z_def * z_def * z_def;\n";
  if (bump) {
    c << "  const lpvfe_real excess = lpvfe_abs(z_def) - lpvfe_spring_bump_stop_gap;\n"
      << "  if (excess > " << t.lit(0.0) << ") force += z_def < " << t.lit(0.0)
      << " ? -(lpvfe_spring_bump_stop_k * excess) : lpvfe_spring_bump_stop_k * excess;\n";
  }
  c << "  return force - lpvfe_spring_k_s * z_def;\n}\n\n";
  p.code = c.str();
  p.flops = {"known spring force", 7 + (bump ? 3 : 0), 0};
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// estimation::LpvObserver: the FOH tables, interpolate() and step().
std::string matrixRows(const Eigen::MatrixXd& M, const Target& t, const std::string& field, const std::string& indent) {
  std::ostringstream out;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    out << indent << "{";
    for (Eigen::Index j = 0; j < M.cols(); ++j) out << (j ? ", " : "") << t.lit(M(i, j), field);
    out << "}" << (i + 1 < M.rows() ? ",\n" : "");
  }
  return out.str();
}

std::string matrixTable(const std::string& name, const std::vector<Eigen::MatrixXd>& list, const Target& t,
                        const std::string& field) {
  std::ostringstream out;
  out << "static const lpvfe_real " << name << "[LPVFE_GRID_POINTS][LPVFE_OBSERVER_STATES][" << list.front().cols() << "] = {\n";
  for (std::size_t k = 0; k < list.size(); ++k) {
    out << "  { /* grid point " << k << " */\n"
        << matrixRows(list[k], t, field + " entry " + std::to_string(k + 1), "    ") << "\n  }" << (k + 1 < list.size() ? ",\n" : "\n");
  }
  out << "};\n";
  return out.str();
}

Part generateLpvObserver(const Design& d, const Target& t, std::size_t* table_bytes) {
  const io::GainsFile& g = *d.gains;
  const int n = d.n;
  const std::string zero = t.lit(0.0);
  Part p;
  p.state = "/* estimation::LpvObserver: the observer state x_a_hat = [z_s, z_s', z_us, z_us', alpha, w_m...] and the\n"
            " * previous sample's inputs. */\ntypedef struct {\n  lpvfe_damper_model damper;\n"
            "  lpvfe_real x[LPVFE_OBSERVER_STATES]; /* SI units; x[LPVFE_ALPHA_INDEX] is alpha (unfiltered) */\n"
            "  lpvfe_real alpha_filtered;           /* alpha_hat after the output low-pass */\n"
            "  int started;\n"
            "  lpvfe_real previous_input[3];        /* v[k-1] = [z_def m, zs_ddot m/s^2, u N] */\n"
            "  lpvfe_real previous_rho;             /* N */\n} lpvfe_lpv_observer;\n";
  std::ostringstream c;
  c << "/* ---- LPV observer tables (gains file [discrete], exact first-order hold at T = " << g.sample_time << " s) ------\n"
    << " * x[k] = Phi(r) x[k-1] + Gamma(r) v[k-1] + GammaRamp(r) (v[k] - v[k-1]), v = [z_def; zs_ddot; u], r the\n"
    << " * interval's mean rho; Phi, Gamma, GammaRamp linear in rho between grid points of one segment. */\n"
    << "#define LPVFE_GRID_POINTS " << g.rho_grid.size() << "\n#define LPVFE_SEGMENTS " << d.segments.size() << "\n\n"
    << "static const lpvfe_real lpvfe_rho_max = " << t.lit(g.rho_max, "design.rho_max") << "; /* N */\n";
  if (d.banded) {
    c << "static const lpvfe_real lpvfe_rho_eps = " << t.lit(g.rho_eps, "design.rho_eps") << "; /* N: alpha held for |rho| < rho_eps */\n"
      << "static const lpvfe_real lpvfe_rate_freeze = " << t.lit(d.rate_freeze)
      << "; /* m/s: alpha held for |z_def_dot| < this (" << d.options.observer.rate_uncertainty_factor
      << " x the rate's noise std) */\n";
  }
  c << "static const lpvfe_real lpvfe_output_decay = " << t.lit(d.output_decay) << "; /* e^{-T/"
    << d.options.observer.output_time_constant << " s}: alpha_hat low-pass */\n"
    << "static const lpvfe_real lpvfe_output_gain = " << t.lit(1.0 - d.output_decay) << ";\n"
    << "static const lpvfe_real lpvfe_alpha_initial = " << t.lit(d.options.observer.alpha_initial) << ";\n\n";
  c << "/* rho grid, N (ascending; a repeated point starts a new segment) */\n"
    << "static const lpvfe_real lpvfe_rho_grid[LPVFE_GRID_POINTS] = {";
  for (std::size_t i = 0; i < g.rho_grid.size(); ++i) {
    c << (i % 6 == 0 ? "\n  " : " ") << t.lit(g.rho_grid[i], "discrete.rho_grid") << (i + 1 < g.rho_grid.size() ? "," : "");
  }
  c << "\n};\n\n/* Segments: grid index ranges [first, last]; frozen: the band |rho| < rho_eps where alpha is held. */\n"
    << "typedef struct {\n  unsigned short first, last;\n  unsigned char frozen;\n} lpvfe_segment;\n"
    << "static const lpvfe_segment lpvfe_segments[LPVFE_SEGMENTS] = {\n";
  for (std::size_t s = 0; s < d.segments.size(); ++s) {
    c << "  {" << d.segments[s].first << ", " << d.segments[s].last << ", " << (d.segments[s].frozen ? 1 : 0) << "}"
      << (s + 1 < d.segments.size() ? "," : "") << " /* rho in [" << g.rho_grid[d.segments[s].first] << ", "
      << g.rho_grid[d.segments[s].last] << "] N */\n";
  }
  c << "};\n\n/* Phi (1), Gamma and GammaRamp (columns: z_def m, zs_ddot m/s^2, u N) per grid point */\n"
    << matrixTable("lpvfe_phi", g.phi, t, "discrete.phi") << matrixTable("lpvfe_gamma", g.gamma, t, "discrete.gamma")
    << matrixTable("lpvfe_gamma_ramp", g.gamma_ramp, t, "discrete.gamma_ramp") << "\n";
  *table_bytes = t.realBytes() * g.rho_grid.size() * (1 + static_cast<std::size_t>(n) * (n + 6));

  // interpolate(): the segment of the right kind nearest rho, the grid interval, the weight.
  c << "/* LpvObserver::interpolate: the segment of the right kind (frozen or not) that contains rho or is nearest,\n"
    << " * rho clamped into it, the grid interval [i-1, i] (std::upper_bound), and the weight w of point i. */\n"
    << "static unsigned lpvfe_interpolate(lpvfe_real rho, lpvfe_real *weight)\n{\n";
  if (d.banded) {
    c << "  const unsigned char frozen = lpvfe_abs(rho) < lpvfe_rho_eps;\n";
  } else {
    c << "  const unsigned char frozen = 0; /* paper-vertex schedule: one kind of segment */\n";
  }
  c << "  unsigned s, best = LPVFE_SEGMENTS, first, last, lo, count, i;\n"
    << "  lpvfe_real best_distance = " << zero << ", r;\n"
    << "  for (s = 0; s < LPVFE_SEGMENTS; ++s) {\n"
    << "    lpvfe_real a, b, distance;\n"
    << "    if (lpvfe_segments[s].frozen != frozen) continue;\n"
    << "    a = lpvfe_rho_grid[lpvfe_segments[s].first];\n    b = lpvfe_rho_grid[lpvfe_segments[s].last];\n"
    << "    distance = rho < a ? a - rho : (rho > b ? rho - b : " << zero << ");\n"
    << "    if (best == LPVFE_SEGMENTS || distance < best_distance) {\n"
    << "      best = s;\n      best_distance = distance;\n    }\n  }\n"
    << "  first = lpvfe_segments[best].first;\n  last = lpvfe_segments[best].last;\n"
    << "  r = lpvfe_clamp(rho, lpvfe_rho_grid[first], lpvfe_rho_grid[last]);\n"
    << "  /* upper bound: the first grid point of the segment above r */\n"
    << "  lo = first;\n  count = last - first + 1u;\n"
    << "  while (count > 0u) {\n    const unsigned half = count / 2u;\n"
    << "    if (!(r < lpvfe_rho_grid[lo + half])) {\n      lo += half + 1u;\n      count -= half + 1u;\n"
    << "    } else {\n      count = half;\n    }\n  }\n"
    << "  i = lo < first + 1u ? first + 1u : (lo > last ? last : lo);\n"
    << "  *weight = (r - lpvfe_rho_grid[i - 1u]) / (lpvfe_rho_grid[i] - lpvfe_rho_grid[i - 1u]);\n"
    << "  return i;\n}\n\n";
  int most_segments = 0;
  for (const bool frozen : {false, true}) {
    most_segments = std::max(most_segments, static_cast<int>(std::count_if(d.segments.begin(), d.segments.end(),
                                                                           [&](const Design::Segment& s) { return s.frozen == frozen; })));
  }

  c << "static void lpvfe_lpv_observer_reset(lpvfe_lpv_observer *o)\n{\n  unsigned j;\n"
    << "  lpvfe_damper_model_reset(&o->damper);\n"
    << "  for (j = 0; j < LPVFE_OBSERVER_STATES; ++j) o->x[j] = " << zero << ";\n"
    << "  o->x[LPVFE_ALPHA_INDEX] = lpvfe_alpha_initial;\n  o->started = 0;\n"
    << "  o->alpha_filtered = lpvfe_alpha_initial;\n"
    << "  for (j = 0; j < 3; ++j) o->previous_input[j] = " << zero << ";\n"
    << "  o->previous_rho = " << zero << ";\n}\n\n";

  c << "/* LpvObserver::step = prepare(raw) then finish(aligned zs_ddot). Fills alpha_hat, rho, z_def_dot and alpha_updating of *out. */\n"
    << "static void lpvfe_lpv_observer_step(lpvfe_lpv_observer *o, const lpvfe_observer_input *raw, lpvfe_observer_output *out)\n{\n"
    << "  /* prepare(): the damper model on the raw sample; the rest of the step uses the aligned sample */\n"
    << "  /* the model's own force: only the gain schedule is clamped to the design range (lpv_observer.h) */\n"
    << "  const lpvfe_real rho = lpvfe_damper_model_step(&o->damper, raw);\n"
    << "  const lpvfe_observer_input *sample = &o->damper.rate.aligned;\n"
    << "  const lpvfe_real rate = sample->z_def_dot;\n"
    << "  lpvfe_real input[3], interval_rho, schedule_rho, scale;\n"
    << "  /* finish(zs_ddot) */\n"
    << "  out->z_def_dot = rate;\n"
    << "  input[0] = sample->z_def;\n  input[1] = sample->zs_ddot;\n  input[2] = lpvfe_known_spring_force(sample->z_def);\n"
    << "  interval_rho = o->started ? " << t.lit(0.5) << " * (o->previous_rho + rho) : rho;\n"
    << "  schedule_rho = lpvfe_clamp(interval_rho, -lpvfe_rho_max, lpvfe_rho_max);\n"
    << "  /* beyond the design range the edge observer runs on alpha scaled by s = rho / rho_max */\n"
    << "  out->outside_design_range = lpvfe_abs(interval_rho) > lpvfe_rho_max;\n"
    << "  scale = out->outside_design_range ? interval_rho / schedule_rho : " << t.lit(1.0) << ";\n";
  if (d.banded) {
    c << "  /* alpha is held in the band |rho| < rho_eps and where the sign of the rate is a coin toss */\n"
      << "  out->alpha_updating = !(lpvfe_abs(interval_rho) < lpvfe_rho_eps) && !(lpvfe_abs(rate) < lpvfe_rate_freeze);\n";
  } else {
    c << "  out->alpha_updating = 1; /* paper-vertex schedule: no frozen band, no rate hold */\n";
  }
  c << "  if (o->started) {\n"
    << "    lpvfe_real w, next[LPVFE_OBSERVER_STATES], change[3];\n"
    << "    const unsigned i = lpvfe_interpolate(schedule_rho, &w);\n"
    << "    const lpvfe_real alpha_before = o->x[LPVFE_ALPHA_INDEX];\n"
    << "    const lpvfe_real w0 = " << t.lit(1.0) << " - w; /* weight of grid point i - 1 */\n"
    << "    unsigned row, col;\n"
    << "    o->x[LPVFE_ALPHA_INDEX] = scale * alpha_before;\n"
    << "    for (col = 0; col < 3; ++col) change[col] = input[col] - o->previous_input[col];\n"
    << "    for (row = 0; row < LPVFE_OBSERVER_STATES; ++row) {\n"
    << "      /* each entry interpolated ((1 - w) M[i-1] + w M[i]) and multiplied as it is read */\n"
    << "      lpvfe_real free_response = (w0 * lpvfe_phi[i - 1u][row][0] + w * lpvfe_phi[i][row][0]) * o->x[0];\n"
    << "      lpvfe_real held = (w0 * lpvfe_gamma[i - 1u][row][0] + w * lpvfe_gamma[i][row][0]) * o->previous_input[0];\n"
    << "      lpvfe_real ramp = (w0 * lpvfe_gamma_ramp[i - 1u][row][0] + w * lpvfe_gamma_ramp[i][row][0]) * change[0];\n"
    << "      for (col = 1; col < LPVFE_OBSERVER_STATES; ++col) {\n"
    << "        free_response += (w0 * lpvfe_phi[i - 1u][row][col] + w * lpvfe_phi[i][row][col]) * o->x[col];\n      }\n"
    << "      for (col = 1; col < 3; ++col) {\n"
    << "        held += (w0 * lpvfe_gamma[i - 1u][row][col] + w * lpvfe_gamma[i][row][col]) * o->previous_input[col];\n"
    << "        ramp += (w0 * lpvfe_gamma_ramp[i - 1u][row][col] + w * lpvfe_gamma_ramp[i][row][col]) * change[col];\n      }\n"
    << "      next[row] = free_response + held + ramp;\n    }\n"
    << "    for (row = 0; row < LPVFE_OBSERVER_STATES; ++row) o->x[row] = next[row];\n"
    << "    /* in the band the table's alpha row is the identity row in exact arithmetic: hold alpha bit for bit */\n"
    << "    o->x[LPVFE_ALPHA_INDEX] = out->alpha_updating ? next[LPVFE_ALPHA_INDEX] / scale : alpha_before;\n  }\n"
    << "  o->started = 1;\n"
    << "  o->previous_input[0] = input[0];\n  o->previous_input[1] = input[1];\n  o->previous_input[2] = input[2];\n"
    << "  o->previous_rho = rho;\n  out->rho = rho;\n"
    << "  o->alpha_filtered = lpvfe_output_decay * o->alpha_filtered + lpvfe_output_gain * o->x[LPVFE_ALPHA_INDEX];\n"
    << "  out->alpha_hat = o->alpha_filtered;\n}\n\n";
  p.code = c.str();
  // interval rho (2), nearest-segment distances (1 per segment of one kind), weight (3: 2 subtractions and a
  // division, + 1 for 1 - w), input change (3), per row: Phi n blends of 3 and n multiplies with n - 1 adds,
  // Gamma and GammaRamp 3 blends of 3, 3 multiplies, 2 adds each, and 2 adds to combine; the low-pass (3).
  p.flops = {"LPV observer update", 2 + most_segments + 4 + 3 + n * ((5 * n - 1) + 2 * 14 + 2) + 3, 0};
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// estimation::FaultAlarm: threshold, persistence, excitation gate; the window as a bit ring.
Part generateFaultAlarm(const Design& d, const Target& t) {
  const estimation::AlarmOptions& a = d.options.alarm;
  const double T = d.gains->sample_time;
  const auto window = static_cast<unsigned long>(std::ceil(a.excitation_window / T));
  const auto persistence = static_cast<unsigned long>(std::ceil(a.persistence / T));
  // The gate is evaluated only with a full window: excited_count >= min_excited_fraction * window, i.e. the
  // smallest integer count that passes the library's double comparison.
  const auto min_excited = static_cast<unsigned long>(std::ceil(a.min_excited_fraction * static_cast<double>(window)));
  Part p;
  // The verdict's mismatch test is a second FaultAlarm in the library (fault_verdict.h) with the same gate
  // (the same window over the same alpha_updating): here it shares the gate's ring and keeps only its
  // counters, so the verdict costs 20 B (float) to 40 B (double) of state instead of a second ring.
  p.state = "/* estimation::FaultAlarm's persistence counters, for one threshold. */\ntypedef struct {\n"
            "  uint_least32_t above, below; /* samples with the loss above / below the thresholds */\n"
            "  lpvfe_real loss_sum;\n  int active;\n  lpvfe_real severity;\n} lpvfe_alarm_counters;\n\n"
            "/* estimation::FaultAlarm: the excitation window (a ring of bits: was alpha updated at that sample), the\n"
            " * fault alarm's counters and the verdict's mismatch test's (estimation/fault_verdict.h). */\ntypedef struct {\n"
            "  unsigned char excited[(LPVFE_ALARM_WINDOW + 7u) / 8u];\n"
            "  uint_least32_t next, filled, excited_count; /* samples */\n"
            "  int verdict_available;\n"
            "  lpvfe_alarm_counters loss;   /* on 1 - alpha_hat: the fault alarm */\n"
            "  lpvfe_alarm_counters excess; /* on 1 - (2 - alpha_hat) = alpha_hat - 1: model mismatch */\n"
            "} lpvfe_fault_alarm;\n";
  std::ostringstream c;
  c << "/* ---- Fault alarm and verdict (estimation/fault_alarm.h, fault_verdict.h) ---------------------------------\n"
    << " * loss = 1 - alpha_hat > " << a.threshold << " for " << a.persistence << " s raises the alarm, loss < " << a.threshold - a.hysteresis
    << " for as long clears it; no verdict\n"
    << " * unless alpha was updated at least " << a.min_excited_fraction << " of the last " << a.excitation_window
    << " s. Severity: the mean loss over the persistence run.\n"
    << " * The mismatch test: the same on 2 - alpha_hat with the threshold " << d.options.mismatch_threshold
    << " (alpha_hat - 1 above it persistently while excited). */\n"
    << "#define LPVFE_ALARM_PERSISTENCE " << persistence << "u /* samples */\n"
    << "#define LPVFE_ALARM_MIN_EXCITED " << min_excited << "u /* samples of the window */\n"
    << "static const lpvfe_real lpvfe_alarm_threshold = " << t.lit(a.threshold) << ";\n"
    << "static const lpvfe_real lpvfe_alarm_clear = " << t.lit(a.threshold - a.hysteresis) << "; /* threshold - hysteresis */\n"
    << "static const lpvfe_real lpvfe_mismatch_threshold = " << t.lit(d.options.mismatch_threshold) << ";\n"
    << "static const lpvfe_real lpvfe_mismatch_clear = " << t.lit(d.options.mismatch_threshold - a.hysteresis)
    << "; /* threshold - hysteresis */\n\n"
    << "static void lpvfe_alarm_counters_reset(lpvfe_alarm_counters *k)\n{\n"
    << "  k->above = k->below = 0;\n  k->loss_sum = " << t.lit(0.0) << ";\n  k->active = 0;\n  k->severity = " << t.lit(0.0)
    << ";\n}\n\n"
    << "static void lpvfe_fault_alarm_reset(lpvfe_fault_alarm *a)\n{\n  unsigned j;\n"
    << "  for (j = 0; j < sizeof a->excited; ++j) a->excited[j] = 0;\n"
    << "  a->next = a->filled = a->excited_count = 0;\n  a->verdict_available = 0;\n"
    << "  lpvfe_alarm_counters_reset(&a->loss);\n  lpvfe_alarm_counters_reset(&a->excess);\n}\n\n"
    << R"(static void lpvfe_alarm_counters_step(lpvfe_alarm_counters *k, lpvfe_real loss, lpvfe_real threshold, lpvfe_real clear)
{
  if (loss > threshold) {
    k->loss_sum = k->above == 0u ? loss : k->loss_sum + loss;
    ++k->above;
  } else {
    k->above = 0;
  }
  k->below = loss < clear ? k->below + 1u : 0u;
  if (!k->active && k->above >= LPVFE_ALARM_PERSISTENCE) {
    k->active = 1;
    k->severity = k->loss_sum / (lpvfe_real)k->above;
  } else if (k->active && k->below >= LPVFE_ALARM_PERSISTENCE) {
    k->active = 0;
    k->severity = )" << t.lit(0.0) << R"(;
  } else if (k->active && k->above > 0u) {
    k->severity = k->loss_sum / (lpvfe_real)k->above;
  }
}

static void lpvfe_fault_alarm_step(lpvfe_fault_alarm *a, lpvfe_real alpha_hat, int alpha_updating)
{
  const unsigned byte = (unsigned)(a->next / 8u);
  const unsigned char bit = (unsigned char)(1u << (a->next % 8u));
  if (a->filled == LPVFE_ALARM_WINDOW) {
    if (a->excited[byte] & bit) --a->excited_count;
  } else {
    ++a->filled;
  }
  if (alpha_updating) {
    a->excited[byte] = (unsigned char)(a->excited[byte] | bit);
    ++a->excited_count;
  } else {
    a->excited[byte] = (unsigned char)(a->excited[byte] & (unsigned char)~bit);
  }
  a->next = (a->next + 1u) % LPVFE_ALARM_WINDOW;
  a->verdict_available = a->filled == LPVFE_ALARM_WINDOW && a->excited_count >= LPVFE_ALARM_MIN_EXCITED;
  if (!a->verdict_available) return; /* counters hold: a held alpha_hat is no new evidence */
  lpvfe_alarm_counters_step(&a->loss, )" << t.lit(1.0) << R"( - alpha_hat, lpvfe_alarm_threshold, lpvfe_alarm_clear);
  lpvfe_alarm_counters_step(&a->excess, )" << t.lit(1.0) << " - (" << t.lit(2.0) << R"( - alpha_hat), lpvfe_mismatch_threshold,
                            lpvfe_mismatch_clear);
}

)";
  p.code = c.str();
  // Per verdict: 1 - alpha_hat, the loss sum, the severity (3); the mismatch test the same on 2 - alpha_hat (4).
  p.flops = {"fault alarm and verdict", 7, 0};
  // The state struct needs the window size: the macro goes to the header with it.
  p.state = "#define LPVFE_ALARM_WINDOW " + std::to_string(window) + "u /* samples: the excitation window */\n" + p.state;
  return p;
}

// ---------------------------------------------------------------------------------------------------------
std::string provenance(const Design& d, const Target& t, const FlopCount& flops, std::size_t table_bytes) {
  const io::GainsFile& g = *d.gains;
  std::ostringstream c;
  c << " * Generated by lpvfe codegen " << kVersion << " (" << t.real() << " precision) from the gains file\n"
    << " *   " << g.source << "\n"
    << " * Do not edit: regenerate it (lpvfe codegen --gains GAINS" << (t.single() ? " --float" : "") << " -o DIR).\n"
    << " *\n * Provenance of the gains file:\n"
    << " *   vehicle:   " << g.vehicle.name << " (vehicle file " << g.vehicle_file << ")\n"
    << " *   design:    " << g.scheduling << " schedule, " << g.objective << " objective, rho_max " << g.rho_max
    << " N, rho_eps " << g.rho_eps << " N,\n"
    << " *              decay rate " << g.decay_rate << " 1/s, max pole " << g.max_pole_magnitude << " rad/s, gamma_inf "
    << g.gamma_inf << " 1/m, trace_n " << g.trace_n << ",\n"
    << " *              road model " << g.road_model << " (" << g.road_parameter << " rad/s), solver " << g.solver_status << "\n"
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
  c << " * Constant tables: " << table_bytes << " bytes (" << g.rho_grid.size() << " grid points, " << d.n << " states).\n";
  return c.str();
}

std::string generateApi(const Design& d, const Target& t, const std::vector<Part>& parts, const FlopCount& flops,
                        std::size_t table_bytes, bool math, std::string* source) {
  const io::GainsFile& g = *d.gains;
  std::ostringstream h;
  h << "/* lpvfe_observer.h: the lpvfe LPV fault estimator for ER dampers, as dependency-free C99.\n"
    << provenance(d, t, flops, table_bytes)
    << " *\n * Use (docs/embedded.md):\n"
    << " *   static lpvfe_observer obs;             the caller owns the state (static, stack or a member)\n"
    << " *   lpvfe_observer_init(&obs);             once; lpvfe_observer_reset(&obs) restarts from alpha_hat = 1\n"
    << " *   every T: in.z_def = ...; in.zs_ddot = ...; in.d_c = ...; in.has_z_def_dot = 0;\n"
    << " *            lpvfe_observer_step(&obs, &in, &out);   out.alpha_hat, out.alarm_active, ...\n"
    << " * The outputs of a step are those of the sample LPVFE_OBSERVER_DELAY steps earlier (the centred rate estimate).\n"
    << " * Inputs must be finite: hold the previous sample when a sensor sample is lost.\n"
    << " * Dependencies: <stdint.h>" << (math ? ", <math.h> (" + t.math(g.vehicle.damper.smooth_sign_velocity > 0.0 ? "tanh" : "pow") +
                                                   (g.vehicle.damper.smooth_sign_velocity > 0.0 && g.vehicle.damper.beta2 != 1.0 ? ", " + t.math("pow") : "") + ")"
                                             : "")
    << "; no malloc, no global state.\n */\n"
    << "#ifndef LPVFE_OBSERVER_H\n#define LPVFE_OBSERVER_H\n\n#include <stdint.h>\n\n"
    << "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n"
    << "typedef " << t.real() << " lpvfe_real;\n\n"
    << "#define LPVFE_OBSERVER_SAMPLE_TIME " << t.lit(g.sample_time) << " /* s */\n"
    << "#define LPVFE_OBSERVER_STATES " << d.n << "\n#define LPVFE_ALPHA_INDEX " << g.alpha_index << "\n"
    << "#define LPVFE_OBSERVER_DELAY " << d.delay << " /* samples: each step's outputs are those of the sample this many steps ago */\n"
    << "#define LPVFE_OBSERVER_FLOPS_PER_STEP " << flops.total() << "\n"
    << "#define LPVFE_OBSERVER_USES_MATH_H " << (math ? 1 : 0) << "\n\n"
    << R"(/* One sample of the sensors, SI units. */
typedef struct {
  lpvfe_real z_def;     /* m: suspension deflection z_s - z_us, as measured */
  lpvfe_real zs_ddot;   /* m/s^2: vertical acceleration of the chassis above the damper */
  lpvfe_real d_c;       /* fraction in [0, 1]: the PWM duty cycle applied over the sample that starts now */
  int has_z_def_dot;    /* 1: z_def_dot is a measured rate; 0: the rate is differentiated from z_def */
  lpvfe_real z_def_dot; /* m/s: read only when has_z_def_dot is 1 */
} lpvfe_observer_input;

/* The verdict codes (lpvfe_observer_output.verdict), as the library's estimation::Verdict and the
 * verdict_<estimator> columns of lpvfe simulate / estimate. */
#define LPVFE_VERDICT_NOT_EXCITED 0    /* alpha updated too rarely to tell: never reported as healthy */
#define LPVFE_VERDICT_HEALTHY 1
#define LPVFE_VERDICT_DEGRADED 2       /* the fault alarm is raised */
#define LPVFE_VERDICT_MODEL_MISMATCH 3 /* alpha_hat persistently above 1: the model is not this damper's */

/* The estimate after the sample. */
typedef struct {
  lpvfe_real alpha_hat;  /* loss-of-effectiveness factor: 1 healthy, 0.5 half the force (output low-pass applied) */
  int alarm_active;      /* 1 while the fault alarm is raised */
  int verdict_available; /* 1 while the excitation gate is open (the alarm can change) */
  int verdict;           /* LPVFE_VERDICT_*: what the estimate says of the damper now (estimation/fault_verdict.h) */
  lpvfe_real severity;   /* mean loss 1 - alpha_hat over the persistence run while active, else 0 */
  lpvfe_real rho;        /* N: the force a healthy damper would deliver (the scheduling variable) */
  lpvfe_real z_def_dot;  /* m/s: the rate the damper model used */
  int alpha_updating;    /* 0 while alpha is held (|rho| < rho_eps or the rate's sign uncertain) */
  int outside_design_range; /* 1 while |rho| > rho_max: the edge gain, outside the guarantee for a varying rho */
} lpvfe_observer_output;

)";
  for (const Part& part : parts) {
    if (!part.state.empty()) h << part.state << "\n";
  }
  h << R"(/* The whole estimator's state: the caller owns it; no function keeps any other state. */
typedef struct {
  lpvfe_lpv_observer lpv;
  lpvfe_fault_alarm alarm;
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

  std::string body;
  for (const Part& part : parts) body += part.code;
  std::ostringstream c;
  c << "/* lpvfe_observer.c: the lpvfe LPV fault estimator for ER dampers, as dependency-free C99.\n"
    << provenance(d, t, flops, table_bytes) << " */\n"
    << "#include \"lpvfe_observer.h\"\n" << (math ? "\n#include <math.h>\n" : "") << "\n"
    << "/* std::abs and std::clamp, without <math.h> */\n";
  if (body.find("lpvfe_abs(") != std::string::npos) {  // not with the paper-vertex schedule and no bump stop
    c << "static lpvfe_real lpvfe_abs(lpvfe_real v) { return v < " << t.lit(0.0) << " ? -v : v; }\n";
  }
  c << "static lpvfe_real lpvfe_clamp(lpvfe_real v, lpvfe_real lo, lpvfe_real hi) { return v < lo ? lo : (hi < v ? hi : v); }\n\n";
  c << body << R"(/* ---- Public API: the observer, then the alarm on its output (as sim::runEstimators) ----------------------- */
void lpvfe_observer_init(lpvfe_observer *observer) { lpvfe_observer_reset(observer); }

void lpvfe_observer_reset(lpvfe_observer *observer)
{
  lpvfe_lpv_observer_reset(&observer->lpv);
  lpvfe_fault_alarm_reset(&observer->alarm);
}

void lpvfe_observer_step(lpvfe_observer *observer, const lpvfe_observer_input *input, lpvfe_observer_output *output)
{
  lpvfe_lpv_observer_step(&observer->lpv, input, output);
  lpvfe_fault_alarm_step(&observer->alarm, output->alpha_hat, output->alpha_updating);
  output->alarm_active = observer->alarm.loss.active;
  output->verdict_available = observer->alarm.verdict_available;
  output->severity = observer->alarm.loss.severity;
  /* Precedence: degraded > model_mismatch > not_excited > healthy. */
  if (observer->alarm.loss.active) {
    output->verdict = LPVFE_VERDICT_DEGRADED;
  } else if (observer->alarm.excess.active) {
    output->verdict = LPVFE_VERDICT_MODEL_MISMATCH;
  } else if (!observer->alarm.verdict_available) {
    output->verdict = LPVFE_VERDICT_NOT_EXCITED;
  } else {
    output->verdict = LPVFE_VERDICT_HEALTHY;
  }
}
)";
  *source = c.str();
  return h.str();
}

Design makeDesign(const io::GainsFile& gains, const CodegenOptions& options) {
  Design d;
  d.gains = &gains;
  d.options = options;
  d.n = gains.states();
  // The library's own checks first: they are the definition of a usable gains file and options.
  try {
    const estimation::LpvObserver observer(gains, d.options.observer);
    const estimation::FaultVerdict verdict(estimation::VerdictOptions{d.options.alarm, d.options.mismatch_threshold},
                                           gains.sample_time);
    (void)observer;
    (void)verdict;
  } catch (const std::invalid_argument& e) {
    throw InputError(gains.source + ": cannot generate an observer: " + e.what());
  }
  if (gains.alpha_index < 0 || gains.alpha_index >= d.n) {
    throw InputError(gains.source + ": key 'model.alpha_index' is " + std::to_string(gains.alpha_index) + ", outside the " +
                     std::to_string(d.n) + " states");
  }
  if (gains.rho_grid.size() > 65535) throw InputError(gains.source + ": key 'discrete.rho_grid' has more than 65535 points");
  d.banded = gains.scheduling == "banded";
  // Segments exactly as LpvObserver's constructor forms them.
  Design::Segment current;
  for (std::size_t i = 1; i <= gains.rho_grid.size(); ++i) {
    if (i == gains.rho_grid.size() || !(gains.rho_grid[i] > gains.rho_grid[i - 1])) {
      current.last = i - 1;
      const double middle = 0.5 * (gains.rho_grid[current.first] + gains.rho_grid[current.last]);
      current.frozen = d.banded && std::abs(middle) < gains.rho_eps;
      d.segments.push_back(current);
      current.first = i;
    }
  }
  for (const Design::Segment& s : d.segments) {
    if (s.first == s.last) {
      throw InputError(gains.source + ": key 'discrete.rho_grid' has a segment of one point (entry " + std::to_string(s.first + 1) +
                       "); the observer interpolates between two");
    }
  }
  const estimation::RateEstimator rate(d.options.observer.rate, gains.sample_time);
  d.delay = rate.delay();
  d.rate_freeze = d.options.observer.rate_uncertainty_factor * gains.noise_z_def * std::sqrt(rate.whiteNoiseGain());
  d.output_decay = d.options.observer.output_time_constant > 0.0
                       ? std::exp(-gains.sample_time / d.options.observer.output_time_constant)
                       : 0.0;
  return d;
}

}  // namespace

GeneratedObserver generateObserver(const io::GainsFile& gains, const CodegenOptions& options) {
  const Design d = makeDesign(gains, options);
  const Target t(options.precision, gains.source);
  GeneratedObserver out;
  std::vector<Part> parts;
  if (options.observer.rate.method == estimation::RateOptions::Method::kCausal) parts.push_back(generateDerivativeFilter(d, t));
  parts.push_back(generateRateEstimator(d, t));
  parts.push_back(generateErDamper(d, t));
  parts.push_back(generateOnlineDamperModel(d, t));
  parts.push_back(generateSpring(d, t));
  parts.push_back(generateLpvObserver(d, t, &out.table_bytes));
  parts.push_back(generateFaultAlarm(d, t));
  // The header's state structs come in this order, each after the ones it contains.
  for (const Part& p : parts) out.flops.blocks.push_back(p.flops);
  out.needs_math_library = out.flops.mathCalls() > 0;
  out.header = generateApi(d, t, parts, out.flops, out.table_bytes, out.needs_math_library, &out.source);
  return out;
}

void writeObserver(const GeneratedObserver& generated, const std::string& directory) {
  const std::filesystem::path dir(directory);
  if (!std::filesystem::is_directory(dir)) {
    throw InputError("output directory '" + directory + "' does not exist or is not a directory");
  }
  const std::string header = (dir / kHeaderName).string();
  const std::string source = (dir / kSourceName).string();
  io::writeFileAtomically(header, [&](std::ostream& out) { out << generated.header; });
  try {
    io::writeFileAtomically(source, [&](std::ostream& out) { out << generated.source; });
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(header, ignored);
    throw;
  }
}

}  // namespace lpvfe::codegen
