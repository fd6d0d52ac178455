/* lpvfe_kernel.h: the run-time fault estimator of lpvfe, per sample, as C99 (docs/architecture.md, "The kernel").
 *
 * This file and lpvfe_kernel.c are the only implementation of the per-sample estimator: the C++ library
 * compiles them (src/estimation wraps them in LpvObserver, RateEstimator, OnlineDamperModel, FaultAlarm,
 * FaultVerdict, DerivativeFilter) and `lpvfe codegen` copies them byte for byte beside the data it generates
 * (the gains as const tables, the options as constants), so the library and the microcontroller code run the
 * same arithmetic.
 *
 * Per sample: the deflection rate (centred Savitzky-Golay fit or causal Tustin filter), the online damper
 * model (eq 13 with its exact first-order-hold lag), the known spring force, the LPV observer update with its
 * schedule in rho (segments, frozen band, rate-uncertainty hold, the scaling beyond rho_max), the output
 * low-pass, the fault alarm (excitation gate, threshold, persistence) and the verdict. The equations and the
 * reasons are in the C++ headers (the headers in include/lpvfe/estimation/) and docs/estimation.md.
 *
 * Rules: no allocation, no global state, no library call but tanh/pow when LPVFE_USE_MATH is 1 (a smooth
 * sign or beta2 != 1). Every design constant comes in a const *_design struct the caller fills (the library
 * from a gains file, codegen as static const data); every state is a caller-owned *_state struct. The
 * excitation window's ring of bits is a separate caller-owned buffer of lpvfe_gate_ring_bytes() bytes, so
 * the state structs have a fixed size for any window length.
 * Units: SI throughout (m, m/s, m/s^2, N, s; the duty cycle a fraction). */
#ifndef LPVFE_KERNEL_H
#define LPVFE_KERNEL_H

#include "lpvfe_config.h" /* LPVFE_FLOAT, LPVFE_USE_MATH, LPVFE_MAX_STATES, LPVFE_MAX_RATE_WINDOW, features */

/* Features compiled in (lpvfe_config.h may set each to 0; a missing one is 1, as in the library's build, which
 * compiles every feature): the code of a feature set to 0 is not in the object, and a design must not ask for
 * it (`lpvfe codegen` writes 1 for exactly what its design uses). */
#ifndef LPVFE_CENTRED_RATE
#define LPVFE_CENTRED_RATE 1 /* the centred Savitzky-Golay rate fit (lpvfe_rate_design.centred = 1) */
#endif
#ifndef LPVFE_CAUSAL_RATE
#define LPVFE_CAUSAL_RATE 1 /* the causal Tustin derivative filter (centred = 0) */
#endif
#ifndef LPVFE_MEASURED_RATE
#define LPVFE_MEASURED_RATE 1 /* has_z_def_dot = 1 is honoured; at 0 the input's flag and rate are ignored */
#endif
#ifndef LPVFE_NONLINEAR_SPRING
#define LPVFE_NONLINEAR_SPRING 1 /* cubic spring, bump stops and the known force u (the third input column) */
#endif
#ifndef LPVFE_TABLE_SCHEDULE
#define LPVFE_TABLE_SCHEDULE 1 /* Phi, Gamma, GammaRamp linear in rho between the grid points (smooth = 0) */
#endif
#ifndef LPVFE_SMOOTH_SCHEDULE
#define LPVFE_SMOOTH_SCHEDULE 1 /* the compact schedule: a quadratic in rho per entry and segment (smooth = 1) */
#endif
#ifndef LPVFE_SCHEDULE_MATRICES
#define LPVFE_SCHEDULE_MATRICES 1 /* lpvfe_lpv_schedule(): the matrices at a rho, for the library's checks */
#endif
#ifndef LPVFE_FULL_API
#define LPVFE_FULL_API 1 /* 0: only lpvfe_estimator_* and lpvfe_gate_ring_bytes are callable; the parts are static */
#endif
#ifndef LPVFE_FMA
#define LPVFE_FMA 0 /* 1 (float only): the products' sums as fmaf, a fused multiply-add (<math.h>) */
#endif
#ifndef LPVFE_STATES
#define LPVFE_STATES 0 /* > 0: the state count fixed at compile time (lpvfe_lpv_design.states must equal it) */
#endif
/* Design constants fixed at compile time (codegen knows them; the library leaves them to the design struct,
 * which must then agree): the alpha state (-1: lpvfe_lpv_design.alpha_index), the compact schedule's columns
 * and constant columns (0: .columns, .constant_columns), the centred rate window (0: .window and .delay; 1:
 * LPVFE_MAX_RATE_WINDOW). */
#ifndef LPVFE_ALPHA_STATE
#define LPVFE_ALPHA_STATE (-1)
#endif
#ifndef LPVFE_SMOOTH_COLUMNS
#define LPVFE_SMOOTH_COLUMNS 0
#endif
#ifndef LPVFE_SMOOTH_CONSTANTS
#define LPVFE_SMOOTH_CONSTANTS 0
#endif
#ifndef LPVFE_SMOOTH_VARYING_ROWS
#define LPVFE_SMOOTH_VARYING_ROWS 1 /* 0: no row of the compact schedule holds polynomials only (row_varying all 0) */
#endif
/* LPVFE_SMOOTH_POSITIONS, if defined (with LPVFE_SMOOTH_COLUMNS > 0): the initialiser {..} of .column_position */
#ifndef LPVFE_FIXED_RATE_WINDOW
#define LPVFE_FIXED_RATE_WINDOW 0
#endif
#ifndef LPVFE_SMOOTH_MAX_COLUMNS
#define LPVFE_SMOOTH_MAX_COLUMNS (LPVFE_MAX_STATES + 6) /* z = [x; v[k-1]; v[k] - v[k-1]] */
#endif

#ifdef __cplusplus
extern "C" {
#endif

#if LPVFE_FLOAT
typedef float lpvfe_real;
#else
typedef double lpvfe_real;
#endif

#define LPVFE_MAX_RATE_DELAY ((LPVFE_MAX_RATE_WINDOW - 1) / 2)

/* One sample of the sensors. */
typedef struct {
  lpvfe_real z_def;     /* m: suspension deflection z_s - z_us */
  lpvfe_real zs_ddot;   /* m/s^2: chassis acceleration above the damper, positive up */
  lpvfe_real d_c;       /* fraction in [0, 1]: the duty applied over the sample that starts now (clamped) */
  int has_z_def_dot;    /* 1: z_def_dot is a measured rate; 0: it is estimated from z_def */
  lpvfe_real z_def_dot; /* m/s: read only when has_z_def_dot is 1 */
} lpvfe_input;

/* The verdict codes (estimation::Verdict, the verdict_<estimator> columns). */
#define LPVFE_VERDICT_NOT_EXCITED 0    /* alpha updated too rarely to tell: never reported as healthy */
#define LPVFE_VERDICT_HEALTHY 1
#define LPVFE_VERDICT_DEGRADED 2       /* the fault alarm is raised */
#define LPVFE_VERDICT_MODEL_MISMATCH 3 /* alpha_hat persistently above 1: the model is not this damper's */

/* The estimate after one sample; it refers to the aligned sample (the rate estimate's delay earlier). */
typedef struct {
  lpvfe_real alpha_hat;     /* loss-of-effectiveness factor, output low-pass applied: 1 healthy */
  int alarm_active;         /* 1 while the fault alarm is raised */
  int verdict_available;    /* 1 while the excitation gate is open */
  int verdict;              /* LPVFE_VERDICT_* */
  lpvfe_real severity;      /* mean loss 1 - alpha_hat over the persistence run while active, else 0 */
  lpvfe_real rho;           /* N: the force a healthy damper would deliver (the scheduling variable) */
  lpvfe_real z_def_dot;     /* m/s: the rate the damper model used */
  int alpha_updating;       /* 0 while alpha is held (frozen band or uncertain rate sign) */
  int outside_design_range; /* 1 while the interval's |rho| > rho_max (the edge gain, alpha scaled) */
} lpvfe_output;

/* ---- Derivative filter (estimation/derivative_filter.h): H(z) = b0 (1 - z^-2) / (1 + a1 z^-1 + a2 z^-2) */
typedef struct {
  lpvfe_real b0, a1, a2; /* 1/s, 1, 1 */
} lpvfe_filter_design;
typedef struct {
  lpvfe_real x1, x2; /* m: z at k-1, k-2 */
  lpvfe_real y1, y2; /* m/s: output at k-1, k-2 */
  int initialised;
} lpvfe_filter_state;
#if LPVFE_CAUSAL_RATE
#if LPVFE_FULL_API
void lpvfe_filter_reset(lpvfe_filter_state *s);             /* the next sample starts the filter at rest */
void lpvfe_filter_reset_at(lpvfe_filter_state *s, lpvfe_real z0); /* at rest on z0 */
lpvfe_real lpvfe_filter_step(const lpvfe_filter_design *d, lpvfe_filter_state *s, lpvfe_real z);
#endif
#endif

/* ---- Rate estimator (estimation/rate_estimator.h) -------------------------------------------------------- */
typedef struct {
  int centred;       /* 1: centred cubic fit over `window` samples; 0: the causal filter */
  unsigned window;   /* samples, odd, <= LPVFE_MAX_RATE_WINDOW (centred); 1 (causal) */
  unsigned delay;    /* (window - 1) / 2 samples */
  lpvfe_real coefficients[LPVFE_MAX_RATE_DELAY + 1]; /* c_0 = 0, c_1 .. c_delay, (m/s)/m */
  lpvfe_filter_design filter; /* causal */
} lpvfe_rate_design;
/* The centred fit needs z_def over the whole window but the other inputs only `delay` samples back: separate
 * rings, the short ones of `delay` samples (k - delay .. k - 1: read, then overwritten with sample k). */
#define LPVFE_RATE_LAGS (LPVFE_MAX_RATE_DELAY > 0 ? LPVFE_MAX_RATE_DELAY : 1)
typedef struct {
#if LPVFE_CENTRED_RATE
  lpvfe_real z_def[LPVFE_MAX_RATE_WINDOW]; /* m: the last `window` deflections, oldest first */
  lpvfe_real zs_ddot[LPVFE_RATE_LAGS];     /* m/s^2: samples k - delay .. k - 1 */
  lpvfe_real d_c[LPVFE_RATE_LAGS];
#if LPVFE_MEASURED_RATE
  lpvfe_real z_def_dot[LPVFE_RATE_LAGS];   /* m/s */
  unsigned char has_z_def_dot[LPVFE_RATE_LAGS];
#endif
  unsigned short oldest_lagged;           /* zs_ddot[oldest_lagged]: sample k - delay */
#endif
  int started;
#if LPVFE_CAUSAL_RATE
  lpvfe_filter_state filter;
#endif
  lpvfe_input aligned; /* sample k - delay with its z_def_dot filled in */
} lpvfe_rate_state;
#if LPVFE_FULL_API
void lpvfe_rate_reset(lpvfe_rate_state *s);
/* Raw sample k in, sample k - delay out (at rest on the first sample until the window fills). */
const lpvfe_input *lpvfe_rate_step(const lpvfe_rate_design *d, lpvfe_rate_state *s, const lpvfe_input *raw);
#endif

/* ---- Online damper model (estimation/online_damper_model.h, vehicle/er_damper.h) ------------------------ */
typedef struct {
  lpvfe_real k_nom, c_nom, beta1, beta2; /* N/m, N.s/m, N, 1 */
  int limited;                           /* 1: clip the static force at +-force_max */
  lpvfe_real force_max;                  /* N */
  lpvfe_real sign_velocity;              /* m/s: > 0 for the smooth sign tanh(v / sign_velocity) */
  lpvfe_real decay, one_minus_decay;     /* a = e^{-T/tau}, 1 - a */
  lpvfe_real ramp_gain;                  /* 1 - (tau/T)(1 - a) */
  lpvfe_rate_design rate;
} lpvfe_damper_design;
typedef struct {
  lpvfe_rate_state rate;
  lpvfe_real force; /* N: F_ER of the aligned sample */
  int started;
  lpvfe_real previous_z_def, previous_rate, previous_duty; /* m, m/s, fraction */
} lpvfe_damper_state;
#if LPVFE_FULL_API
void lpvfe_damper_reset(lpvfe_damper_state *s);
/* The saturated static force of eq 13 (N); `controlled` = lpvfe_damper_controlled_force(d, d_c). */
lpvfe_real lpvfe_damper_controlled_force(const lpvfe_damper_design *d, lpvfe_real d_c);
lpvfe_real lpvfe_damper_static_force(const lpvfe_damper_design *d, lpvfe_real z_def, lpvfe_real z_def_dot,
                                     lpvfe_real controlled);
/* Raw sample k in; rho = F_ER (N) of the aligned sample s->rate.aligned out. */
lpvfe_real lpvfe_damper_step(const lpvfe_damper_design *d, lpvfe_damper_state *s, const lpvfe_input *raw);
#endif

/* ---- Spring (vehicle/corner_forces.h springForce) ----------------------------------------------------- */
typedef struct {
  lpvfe_real k_s, k_s3;               /* N/m, N/m^3 */
  int bump;                           /* 1: bump stops beyond +-bump_stop_gap */
  lpvfe_real bump_stop_gap, bump_stop_k; /* m, N/m */
  int nonlinear;                      /* k_s3 != 0 or bump stops: otherwise F_s = k_s z exactly */
  int compensate;                     /* feed F_s - k_s z_def as the known force u (nonlinear only) */
} lpvfe_spring_design;
#if LPVFE_FULL_API
lpvfe_real lpvfe_spring_force(const lpvfe_spring_design *d, lpvfe_real z_def); /* F_s (N) */
#endif

/* ---- LPV observer (estimation/lpv_observer.h) ----------------------------------------------------------- */
typedef struct {
  unsigned short first, last; /* grid indices, inclusive */
  unsigned char frozen;       /* the band |rho| < rho_eps where alpha is held */
} lpvfe_segment;

/* The compact ("smooth") schedule, derived by the library from the table (estimation/lpv_observer.h). With
 * z = [x[k-1]; v[k-1]; v[k] - v[k-1]] (the inputs' used columns only), x[k] = M(r) z, M = [Phi Gamma GammaRamp].
 * Each entry of M is, per segment, either a constant or c0 + t (c1 + t c2) with t = (r' - centre) scale in
 * [-1, 1]. The columns of z are reordered (column_position) so that in every row the constant entries come
 * first: a row of `row_varying` 0 has constant_columns constants then the rest as quadratics; a row of 1 has
 * every entry as a quadratic. A mirrored segment uses the block of its mirror image: M(-r) = S M(r) diag(S, I),
 * S = diag(1, .., -1 at alpha_index, .., 1) (the banded design's symmetry), r' = -r. */
typedef struct {
  const lpvfe_real *constant; /* per row of row_varying 0: constant_columns values (blocks may share them) */
  const lpvfe_real *varying;  /* per row, per remaining column: c0, c1, c2 (degree 2) or c0, c1 (degree 1) */
  unsigned degree;            /* 1 or 2 */
} lpvfe_smooth_block;
typedef struct {
  unsigned char block;       /* index into smooth_blocks */
  unsigned char mirror;      /* 1: the block of the mirror image, r' = -r and S on both sides */
  lpvfe_real centre, scale;  /* N, 1/N: t = (r' - centre) scale */
} lpvfe_smooth_segment;
typedef struct {
  lpvfe_damper_design damper;
  lpvfe_spring_design spring;
  unsigned states;      /* n <= LPVFE_MAX_STATES */
  unsigned alpha_index; /* the alpha state */
  unsigned grid_points;
  const lpvfe_real *grid; /* N, grid_points, ascending within a segment */
  unsigned segment_count;
  const lpvfe_segment *segments;
  const lpvfe_real *phi;        /* [grid_points][n][n], row-major */
  const lpvfe_real *gamma;      /* [grid_points][n][3]: columns z_def m, zs_ddot m/s^2, u N */
  const lpvfe_real *gamma_ramp; /* [grid_points][n][3] */
  int smooth;                   /* 1: the compact schedule below instead of phi, gamma, gamma_ramp */
  unsigned columns;             /* of z: n + 2 x inputs (inputs 3 with the spring's u, else 2) */
  unsigned constant_columns;    /* the first constant_columns of the reordered z are constant in rows of 0 */
  const unsigned char *column_position; /* [columns]: z[j] is entry column_position[j] of the reordered z */
  const unsigned char *row_varying;  /* [n] */
  const lpvfe_smooth_segment *smooth_segments; /* [segment_count] */
  const lpvfe_smooth_block *smooth_blocks;
  lpvfe_real rho_max, rho_eps;  /* N */
  int banded;                   /* the banded schedule: a frozen band and the rate hold */
  lpvfe_real rate_freeze;       /* m/s: alpha held while |z_def_dot| < this (banded) */
  lpvfe_real output_decay, output_gain; /* e^{-T/time_constant} and 1 - it: the alpha_hat low-pass */
  lpvfe_real alpha_initial;
  /* alpha projected onto [alpha_min, alpha_max] after each update (alpha_min > alpha_max: off) */
  lpvfe_real alpha_min, alpha_max;
} lpvfe_lpv_design;
typedef struct {
  lpvfe_damper_state damper;
  lpvfe_real x[LPVFE_MAX_STATES]; /* SI; x[alpha_index] is alpha before the low-pass */
  lpvfe_real alpha_filtered;
  int started;
#if LPVFE_NONLINEAR_SPRING
  lpvfe_real previous_input[3]; /* v[k-1] = [z_def m, zs_ddot m/s^2, u N] */
#else
  lpvfe_real previous_input[2]; /* u = 0 */
#endif
  lpvfe_real previous_rho;      /* N */
  lpvfe_real rho;               /* N: of the prepared sample */
#if LPVFE_NONLINEAR_SPRING
  lpvfe_real spring_force;      /* N: F_s of the prepared sample (else k_s z_def) */
#endif
} lpvfe_lpv_state;
#if LPVFE_FULL_API
void lpvfe_lpv_reset(const lpvfe_lpv_design *d, lpvfe_lpv_state *s);
/* The step in two phases (coupled corners correct zs_ddot in between): prepare() runs the damper model on raw
 * sample k and returns the aligned sample; finish() completes the step with that sample's zs_ddot (m/s^2) and
 * fills alpha_hat, rho, z_def_dot, alpha_updating and outside_design_range of *out. */
const lpvfe_input *lpvfe_lpv_prepare(const lpvfe_lpv_design *d, lpvfe_lpv_state *s, const lpvfe_input *raw);
void lpvfe_lpv_finish(const lpvfe_lpv_design *d, lpvfe_lpv_state *s, lpvfe_real zs_ddot, lpvfe_output *out);
#endif
#if LPVFE_SCHEDULE_MATRICES
/* The matrices the update uses at the interval's rho `rho` (N, already within [-rho_max, rho_max]), in either
 * schedule: phi [n][n], gamma and gamma_ramp [n][3] row-major (a column the schedule skips is 0); in segment
 * `segment` (rho clamped into it), or in the one the update would choose if segment >= segment_count. For the
 * library's checks of the compact schedule; the update itself forms the products without them. */
void lpvfe_lpv_schedule(const lpvfe_lpv_design *d, unsigned segment, lpvfe_real rho, lpvfe_real *phi, lpvfe_real *gamma,
                        lpvfe_real *gamma_ramp);
#endif

/* ---- Fault alarm and verdict (estimation/fault_alarm.h, fault_verdict.h) ----------------------------------- */
typedef struct {
  unsigned long window;      /* samples of the excitation window */
  unsigned long min_excited; /* samples of the window alpha must have been updated for a verdict */
} lpvfe_gate_design;
typedef struct {
  unsigned long next, filled, excited_count; /* samples */
  int available;                             /* the gate is open */
} lpvfe_gate_state;
unsigned long lpvfe_gate_ring_bytes(const lpvfe_gate_design *d); /* bytes of the caller's ring */
#if LPVFE_FULL_API
void lpvfe_gate_reset(lpvfe_gate_state *s); /* the ring needs no clearing (lpvfe_kernel.c) */
int lpvfe_gate_step(const lpvfe_gate_design *d, lpvfe_gate_state *s, unsigned char *ring, int alpha_updating);
#endif

typedef struct {
  unsigned long persistence; /* samples */
  lpvfe_real threshold, clear; /* loss above: counts towards raising; below (threshold - hysteresis): clearing */
} lpvfe_counters_design;
typedef struct {
  unsigned long above, below; /* samples */
  lpvfe_real loss_sum;
  int active;
  lpvfe_real severity;
} lpvfe_counters_state;
#if LPVFE_FULL_API
void lpvfe_counters_reset(lpvfe_counters_state *s);
void lpvfe_counters_step(const lpvfe_counters_design *d, lpvfe_counters_state *s, lpvfe_real loss);
#endif

typedef struct {
  lpvfe_gate_design gate;
  lpvfe_counters_design loss;   /* the fault alarm on 1 - alpha_hat */
  lpvfe_counters_design excess; /* the mismatch test on 1 - (2 - alpha_hat) */
} lpvfe_verdict_design;
typedef struct {
  lpvfe_gate_state gate;
  lpvfe_counters_state loss, excess;
} lpvfe_verdict_state;
#if LPVFE_FULL_API
void lpvfe_verdict_reset(lpvfe_verdict_state *s);
/* Fills alarm_active, verdict_available, verdict and severity of *out. */
void lpvfe_verdict_step(const lpvfe_verdict_design *d, lpvfe_verdict_state *s, unsigned char *ring, lpvfe_real alpha_hat,
                        int alpha_updating, lpvfe_output *out);
#endif

/* ---- The whole estimator: the observer, then the verdict on its output (as sim::runEstimators) ------------ */
typedef struct {
  lpvfe_lpv_design lpv;
  lpvfe_verdict_design verdict;
} lpvfe_estimator_design;
typedef struct {
  lpvfe_lpv_state lpv;
  lpvfe_verdict_state verdict;
} lpvfe_estimator_state;
void lpvfe_estimator_reset(const lpvfe_estimator_design *d, lpvfe_estimator_state *s);
void lpvfe_estimator_step(const lpvfe_estimator_design *d, lpvfe_estimator_state *s, unsigned char *ring,
                          const lpvfe_input *in, lpvfe_output *out);

#ifdef __cplusplus
}
#endif

#endif /* LPVFE_KERNEL_H */
