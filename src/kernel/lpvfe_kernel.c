/* lpvfe_kernel.c: the run-time fault estimator of lpvfe, per sample, as C99 (lpvfe_kernel.h).
 * Compiled into the C++ library and copied unchanged by `lpvfe codegen`: edit it here only. */
#include "lpvfe_kernel.h"

#if LPVFE_USE_MATH || (LPVFE_FLOAT && LPVFE_FMA)
#include <math.h>
#endif
#if LPVFE_USE_MATH
#if LPVFE_FLOAT
#define LPVFE_TANH tanhf
#define LPVFE_POW powf
#else
#define LPVFE_TANH tanh
#define LPVFE_POW pow
#endif
#endif

/* The estimator's parts are external functions in the library's build (its wrappers call them); with
 * LPVFE_FULL_API 0 (generated code) only lpvfe_estimator_* and lpvfe_gate_ring_bytes are, and the parts are
 * static, so the compiler keeps one inlined copy of each instead of a callable one as well. */
#if LPVFE_FULL_API
#define LPVFE_PART
#else
#define LPVFE_PART static
#endif

#if LPVFE_ALPHA_STATE >= 0
#define LPVFE_A(d) ((unsigned)LPVFE_ALPHA_STATE)
#else
#define LPVFE_A(d) ((d)->alpha_index)
#endif
#if LPVFE_SMOOTH_COLUMNS > 0
#define LPVFE_COLUMNS(d) ((unsigned)LPVFE_SMOOTH_COLUMNS)
#define LPVFE_CONSTANTS(d) ((unsigned)LPVFE_SMOOTH_CONSTANTS)
#else
#define LPVFE_COLUMNS(d) ((d)->columns)
#define LPVFE_CONSTANTS(d) ((d)->constant_columns)
#endif
#if LPVFE_FIXED_RATE_WINDOW
#define LPVFE_WINDOW(d) ((unsigned)LPVFE_MAX_RATE_WINDOW)
#define LPVFE_DELAY(d) ((unsigned)LPVFE_MAX_RATE_DELAY)
#else
#define LPVFE_WINDOW(d) ((d)->window)
#define LPVFE_DELAY(d) ((d)->delay)
#endif

/* a * b + c: fused (one rounding, fmaf) in the float build when LPVFE_FMA is 1, else the plain expression,
 * which C99 evaluates with two roundings (no contraction under -std=c99). */
#if LPVFE_FLOAT && LPVFE_FMA
#define LPVFE_MAC(a, b, c) fmaf((a), (b), (c))
#else
#define LPVFE_MAC(a, b, c) ((a) * (b) + (c))
#endif
/* Loops of a size fixed at compile time (generated code) unrolled where the compiler takes GCC's pragma: the
 * schedule's products keep z in registers, the rate window's shift is a row of loads and stores. */
#if LPVFE_SMOOTH_COLUMNS > 0 && defined(__GNUC__)
#define LPVFE_UNROLL _Pragma("GCC unroll 16")
#else
#define LPVFE_UNROLL
#endif
#if LPVFE_FIXED_RATE_WINDOW && defined(__GNUC__)
#define LPVFE_UNROLL_WINDOW _Pragma("GCC unroll 32")
#else
#define LPVFE_UNROLL_WINDOW
#endif

/* A literal of the real type: exact for the few constants used (0, 0.5, 1, 2), and no double arithmetic in
 * the float build. */
#define LPVFE_C(x) ((lpvfe_real)(x))

/* std::abs and std::clamp without <math.h>; the clamp passes a NaN through as std::clamp does. */
static lpvfe_real lpvfe_abs(lpvfe_real v) { return v < LPVFE_C(0) ? -v : v; }
static lpvfe_real lpvfe_clamp(lpvfe_real v, lpvfe_real lo, lpvfe_real hi) { return v < lo ? lo : (hi < v ? hi : v); }

#if LPVFE_CAUSAL_RATE
/* ---- Derivative filter: direct form I on z_k - z_{k-2}, so a static deflection offset cancels exactly ---- */
LPVFE_PART void lpvfe_filter_reset(lpvfe_filter_state *s)
{
  s->x1 = s->x2 = s->y1 = s->y2 = LPVFE_C(0);
  s->initialised = 0;
}

LPVFE_PART void lpvfe_filter_reset_at(lpvfe_filter_state *s, lpvfe_real z0)
{
  s->x1 = s->x2 = z0;
  s->y1 = s->y2 = LPVFE_C(0);
  s->initialised = 1;
}

LPVFE_PART lpvfe_real lpvfe_filter_step(const lpvfe_filter_design *d, lpvfe_filter_state *s, lpvfe_real z)
{
  lpvfe_real y;
  if (!s->initialised) lpvfe_filter_reset_at(s, z); /* at rest on the first sample: output 0 */
  y = d->b0 * (z - s->x2) - d->a1 * s->y1 - d->a2 * s->y2;
  s->x2 = s->x1;
  s->x1 = z;
  s->y2 = s->y1;
  s->y1 = y;
  return y;
}
#endif

/* ---- Rate estimator ---------------------------------------------------------------------------------- */
LPVFE_PART void lpvfe_rate_reset(lpvfe_rate_state *s)
{
#if LPVFE_CAUSAL_RATE
  lpvfe_filter_reset(&s->filter);
#endif
  s->started = 0;
#if LPVFE_CENTRED_RATE
  s->oldest_lagged = 0;
#endif
}

LPVFE_PART const lpvfe_input *lpvfe_rate_step(const lpvfe_rate_design *d, lpvfe_rate_state *s, const lpvfe_input *raw)
{
#if LPVFE_CENTRED_RATE
  unsigned i, j, lagged;
  const unsigned window = LPVFE_WINDOW(d), lags = LPVFE_DELAY(d);
  lpvfe_real rate = LPVFE_C(0);
#endif
#if LPVFE_CAUSAL_RATE
  if (!d->centred) {
    /* the filter runs even when a rate is measured, so a log may mix both */
    const lpvfe_real filtered = lpvfe_filter_step(&d->filter, &s->filter, raw->z_def);
    s->aligned = *raw;
#if LPVFE_MEASURED_RATE
    if (!raw->has_z_def_dot) s->aligned.z_def_dot = filtered;
#else
    s->aligned.has_z_def_dot = 0;
    s->aligned.z_def_dot = filtered;
#endif
    return &s->aligned;
  }
#endif
#if LPVFE_CENTRED_RATE
  if (!s->started) {
    /* at rest on the first sample */
    for (i = 0; i < window; ++i) s->z_def[i] = raw->z_def;
    for (i = 0; i < lags; ++i) {
      s->zs_ddot[i] = raw->zs_ddot;
      s->d_c[i] = raw->d_c;
#if LPVFE_MEASURED_RATE
      s->z_def_dot[i] = raw->z_def_dot;
      s->has_z_def_dot[i] = (unsigned char)(raw->has_z_def_dot != 0);
#endif
    }
    s->started = 1;
  }
  /* the window in order, oldest first: shifted by one (a fixed-size shift is unrolled into loads and stores) */
  LPVFE_UNROLL_WINDOW
  for (i = 0; i + 1u < window; ++i) s->z_def[i] = s->z_def[i + 1u];
  s->z_def[window - 1u] = raw->z_def;
  /* v = sum_{j=1..h} c_j (z[c + j] - z[c - j]) around the centre c = k - h: antisymmetric weights on
   * differences, so a constant (or a large static offset) cancels exactly. */
  s->aligned.z_def = s->z_def[lags];
  LPVFE_UNROLL_WINDOW
  for (j = 1u; j <= lags; ++j) rate = LPVFE_MAC(d->coefficients[j], s->z_def[lags + j] - s->z_def[lags - j], rate);
  s->aligned.z_def_dot = rate;
  if (lags == 0u) {
    s->aligned.zs_ddot = raw->zs_ddot;
    s->aligned.d_c = raw->d_c;
#if LPVFE_MEASURED_RATE
    s->aligned.has_z_def_dot = raw->has_z_def_dot != 0;
    if (raw->has_z_def_dot) s->aligned.z_def_dot = raw->z_def_dot;
#else
    s->aligned.has_z_def_dot = 0;
#endif
    return &s->aligned;
  }
  /* sample k - delay is the oldest of the short rings: read it, then sample k takes its slot */
  lagged = s->oldest_lagged;
  s->oldest_lagged = (unsigned short)(lagged + 1u == lags ? 0u : lagged + 1u);
  s->aligned.zs_ddot = s->zs_ddot[lagged];
  s->aligned.d_c = s->d_c[lagged];
  s->zs_ddot[lagged] = raw->zs_ddot;
  s->d_c[lagged] = raw->d_c;
#if LPVFE_MEASURED_RATE
  s->aligned.has_z_def_dot = s->has_z_def_dot[lagged];
  if (s->has_z_def_dot[lagged]) s->aligned.z_def_dot = s->z_def_dot[lagged];
  s->z_def_dot[lagged] = raw->z_def_dot;
  s->has_z_def_dot[lagged] = (unsigned char)(raw->has_z_def_dot != 0);
#else
  s->aligned.has_z_def_dot = 0;
#endif
#endif
  return &s->aligned;
}

/* ---- Online damper model ------------------------------------------------------------------------------- */
LPVFE_PART void lpvfe_damper_reset(lpvfe_damper_state *s)
{
  lpvfe_rate_reset(&s->rate);
  s->force = LPVFE_C(0);
  s->started = 0;
  s->previous_z_def = s->previous_rate = s->previous_duty = LPVFE_C(0);
}

/* beta1 d_c^beta2 (N), the duty clamped to [0, 1] (the library refuses one outside before it gets here). */
LPVFE_PART lpvfe_real lpvfe_damper_controlled_force(const lpvfe_damper_design *d, lpvfe_real d_c)
{
  const lpvfe_real duty = lpvfe_clamp(d_c, LPVFE_C(0), LPVFE_C(1));
#if LPVFE_USE_MATH
  if (d->beta2 != LPVFE_C(1)) return d->beta1 * LPVFE_POW(duty, d->beta2);
#endif
  return d->beta1 * duty; /* pow(d, 1) is d exactly */
}

/* k_nom z_def + c_nom z_def_dot + controlled sign(z_def_dot), clipped at +-force_max (eq 13), N. */
LPVFE_PART lpvfe_real lpvfe_damper_static_force(const lpvfe_damper_design *d, lpvfe_real z_def, lpvfe_real z_def_dot,
                                     lpvfe_real controlled)
{
  lpvfe_real sign = (lpvfe_real)((z_def_dot > LPVFE_C(0)) - (z_def_dot < LPVFE_C(0)));
  lpvfe_real force;
#if LPVFE_USE_MATH
  if (d->sign_velocity > LPVFE_C(0)) sign = LPVFE_TANH(z_def_dot / d->sign_velocity);
#endif
  force = d->k_nom * z_def + d->c_nom * z_def_dot + controlled * sign;
  return d->limited ? lpvfe_clamp(force, -d->force_max, d->force_max) : force;
}

/* tau F' + F = F_static, exact for F_static linear over the sample (first-order hold), both ends with the
 * interval's duty: F[k] = a F[k-1] + (1 - a) S0 + (S1 - S0) (1 - (tau/T)(1 - a)). */
LPVFE_PART lpvfe_real lpvfe_damper_step(const lpvfe_damper_design *d, lpvfe_damper_state *s, const lpvfe_input *raw)
{
  const lpvfe_input *in = lpvfe_rate_step(&d->rate, &s->rate, raw);
  const lpvfe_real rate = in->z_def_dot;
  if (s->started) {
    const lpvfe_real controlled = lpvfe_damper_controlled_force(d, s->previous_duty);
    const lpvfe_real start = lpvfe_damper_static_force(d, s->previous_z_def, s->previous_rate, controlled);
    const lpvfe_real end = lpvfe_damper_static_force(d, in->z_def, rate, controlled);
    s->force = d->decay * s->force + d->one_minus_decay * start + (end - start) * d->ramp_gain;
  }
  s->started = 1;
  s->previous_z_def = in->z_def;
  s->previous_rate = rate;
  s->previous_duty = in->d_c;
  return s->force;
}

/* ---- Spring: k_s z + k_s3 z^3 + bump stops, N ---------------------------------------------------------- */
#if LPVFE_NONLINEAR_SPRING || LPVFE_FULL_API
LPVFE_PART lpvfe_real lpvfe_spring_force(const lpvfe_spring_design *d, lpvfe_real z_def)
{
  lpvfe_real force = d->k_s * z_def;
#if LPVFE_NONLINEAR_SPRING
  if (!d->nonlinear) return force;
  force += d->k_s3 * z_def * z_def * z_def;
  if (d->bump) {
    const lpvfe_real excess = lpvfe_abs(z_def) - d->bump_stop_gap;
    if (excess > LPVFE_C(0)) force += z_def < LPVFE_C(0) ? -(d->bump_stop_k * excess) : d->bump_stop_k * excess;
  }
#endif
  return force;
}
#endif

/* ---- LPV observer ------------------------------------------------------------------------------------ */
#if LPVFE_NONLINEAR_SPRING
#define LPVFE_INPUTS 3u
#else
#define LPVFE_INPUTS 2u
#endif
#if LPVFE_STATES > 0
#define LPVFE_N(d) ((unsigned)LPVFE_STATES)
#else
#define LPVFE_N(d) ((d)->states)
#endif

LPVFE_PART void lpvfe_lpv_reset(const lpvfe_lpv_design *d, lpvfe_lpv_state *s)
{
  unsigned j;
  lpvfe_damper_reset(&s->damper);
  /* alpha at alpha_initial, the rest at rest; written per entry, not as a block, so that no compiler turns
   * the loop into a memset call (the object must link without a C library). */
  for (j = 0; j < LPVFE_MAX_STATES; ++j) s->x[j] = j == d->alpha_index ? d->alpha_initial : LPVFE_C(0);
  s->alpha_filtered = d->alpha_initial;
  s->started = 0;
  for (j = 0; j < LPVFE_INPUTS; ++j) s->previous_input[j] = LPVFE_C(0);
  s->previous_rho = s->rho = LPVFE_C(0);
#if LPVFE_NONLINEAR_SPRING
  s->spring_force = LPVFE_C(0);
#endif
}

/* The segment of the right kind (frozen or not) that contains rho or is nearest, and rho clamped into it. */
static unsigned lpvfe_lpv_segment(const lpvfe_lpv_design *d, lpvfe_real rho, lpvfe_real *clamped)
{
  const unsigned char frozen = (unsigned char)(d->banded && lpvfe_abs(rho) < d->rho_eps);
  unsigned k, best = d->segment_count;
  lpvfe_real best_distance = LPVFE_C(0);
  for (k = 0; k < d->segment_count; ++k) {
    lpvfe_real a, b, distance;
    if (d->segments[k].frozen != frozen) continue;
    a = d->grid[d->segments[k].first];
    b = d->grid[d->segments[k].last];
    distance = rho < a ? a - rho : (rho > b ? rho - b : LPVFE_C(0));
    if (best == d->segment_count || distance < best_distance) {
      best = k;
      best_distance = distance;
    }
  }
  /* a segment of each kind exists: the design's builder checks it */
  *clamped = lpvfe_clamp(rho, d->grid[d->segments[best].first], d->grid[d->segments[best].last]);
  return best;
}

#if LPVFE_TABLE_SCHEDULE
/* The grid interval [i-1, i] of the clamped r in segment k (the first point above r, as std::upper_bound,
 * kept inside the segment) and the weight w of point i. */
static unsigned lpvfe_lpv_interval(const lpvfe_lpv_design *d, unsigned k, lpvfe_real r, lpvfe_real *weight)
{
  const unsigned first = d->segments[k].first, last = d->segments[k].last;
  unsigned lo = first, count = last - first + 1u, i;
  while (count > 0u) {
    const unsigned half = count / 2u;
    if (!(r < d->grid[lo + half])) {
      lo += half + 1u;
      count -= half + 1u;
    } else {
      count = half;
    }
  }
  i = lo < first + 1u ? first + 1u : (lo > last ? last : lo);
  *weight = (r - d->grid[i - 1u]) / (d->grid[i] - d->grid[i - 1u]);
  return i;
}

/* x[k] = Phi x[k-1] + Gamma v[k-1] + GammaRamp (v[k] - v[k-1]) at both grid points, then interpolated:
 * y0 + w (y1 - y0) with y = M z. The same as interpolating each entry first ((1 - w) M[i-1] + w M[i]),
 * which costs one multiply more per entry (two fused multiply-adds per entry instead of three operations). */
static void lpvfe_lpv_table_update(const lpvfe_lpv_design *d, unsigned k, lpvfe_real r, const lpvfe_real *x,
                                   const lpvfe_real *previous, const lpvfe_real *change, lpvfe_real *next)
{
  const unsigned n = LPVFE_N(d);
  lpvfe_real w;
  const unsigned i = lpvfe_lpv_interval(d, k, r, &w);
  const lpvfe_real *phi0 = d->phi + (i - 1u) * n * n, *phi1 = d->phi + i * n * n;
  const lpvfe_real *gamma0 = d->gamma + (i - 1u) * n * 3u, *gamma1 = d->gamma + i * n * 3u;
  const lpvfe_real *ramp0 = d->gamma_ramp + (i - 1u) * n * 3u, *ramp1 = d->gamma_ramp + i * n * 3u;
  /* the third input, the spring's nonlinear part, is 0 for a linear spring: its column is skipped */
  const unsigned inputs = d->spring.compensate ? LPVFE_INPUTS : 2u;
  unsigned row, col;
  for (row = 0; row < n; ++row) {
    const lpvfe_real *p0 = phi0 + row * n, *p1 = phi1 + row * n;
    const lpvfe_real *g0 = gamma0 + row * 3u, *g1 = gamma1 + row * 3u;
    const lpvfe_real *r0 = ramp0 + row * 3u, *r1 = ramp1 + row * 3u;
    lpvfe_real y0 = LPVFE_C(0), y1 = LPVFE_C(0);
    for (col = 0; col < inputs; ++col) {
      y0 += g0[col] * previous[col] + r0[col] * change[col];
      y1 += g1[col] * previous[col] + r1[col] * change[col];
    }
    for (col = 0; col < n; ++col) {
      y0 += p0[col] * x[col];
      y1 += p1[col] * x[col];
    }
    next[row] = y0 + w * (y1 - y0);
  }
}
#endif

#if LPVFE_SMOOTH_SCHEDULE
/* The column layout fixed at compile time (generated code: lpvfe_config.h gives the places and says whether any
 * row holds polynomials only), else the design's. */
#ifdef LPVFE_SMOOTH_POSITIONS
static const unsigned char lpvfe_smooth_positions[LPVFE_SMOOTH_COLUMNS] = LPVFE_SMOOTH_POSITIONS;
#define LPVFE_POSITIONS(d) lpvfe_smooth_positions
#else
#define LPVFE_POSITIONS(d) ((d)->column_position)
#endif
/* x[k] = M(r) z on the compact schedule. Per row the sums of the coefficients' products with z, one per power
 * of t: y0 = sum c0 z (the constants and the quadratics' c0), y1 = sum c1 z, y2 = sum c2 z, then
 * y0 + t (y1 + t y2) (Horner on the sums: the same polynomial as each entry's; t multiplies once per row, not
 * per entry, and every product is a multiply-add into a sum). A mirrored segment: S M(-r) diag(S, I) z, i.e.
 * the alpha entry of z and of the result negated (exact). */
static void lpvfe_lpv_smooth_update(const lpvfe_lpv_design *d, unsigned k, lpvfe_real r, const lpvfe_real *x,
                                    const lpvfe_real *previous, const lpvfe_real *change, lpvfe_real *next)
{
  const unsigned n = LPVFE_N(d), a = LPVFE_A(d), columns = LPVFE_COLUMNS(d), constants = LPVFE_CONSTANTS(d);
  const unsigned inputs = (columns - n) / 2u;
  const lpvfe_smooth_segment *segment = &d->smooth_segments[k];
  const lpvfe_smooth_block *block = &d->smooth_blocks[segment->block];
  const lpvfe_real *c = block->constant, *p = block->varying;
  const unsigned stride = block->degree + 1u; /* coefficients per polynomial entry */
  const lpvfe_real t = ((segment->mirror ? -r : r) - segment->centre) * segment->scale;
  const unsigned char *position = LPVFE_POSITIONS(d);
  lpvfe_real ordered[LPVFE_SMOOTH_MAX_COLUMNS];
  unsigned row, col;
  /* z = [x; v[k-1]; v[k] - v[k-1]] written straight into its reordered places (registers, where the places
   * are known at compile time) */
  LPVFE_UNROLL
  for (col = 0; col < n; ++col) ordered[position[col]] = x[col];
  if (segment->mirror) ordered[position[a]] = -x[a];
  LPVFE_UNROLL
  for (col = 0; col < inputs; ++col) {
    ordered[position[n + col]] = previous[col];
    ordered[position[n + inputs + col]] = change[col];
  }
  for (row = 0; row < n; ++row) {
    lpvfe_real y0 = LPVFE_C(0), y1 = LPVFE_C(0), y2 = LPVFE_C(0);
#if LPVFE_SMOOTH_VARYING_ROWS
    if (d->row_varying[row]) {
      /* a row of polynomials only */
      for (col = 0; col < constants; ++col, p += stride) {
        y0 = LPVFE_MAC(p[0], ordered[col], y0);
        y1 = LPVFE_MAC(p[1], ordered[col], y1);
        if (stride == 3u) y2 = LPVFE_MAC(p[2], ordered[col], y2);
      }
    } else
#endif
    {
      LPVFE_UNROLL
      for (col = 0; col < constants; ++col) y0 = LPVFE_MAC(c[col], ordered[col], y0);
      c += constants;
    }
    if (stride == 3u) {
      LPVFE_UNROLL
      for (col = constants; col < columns; ++col, p += 3) {
        y0 = LPVFE_MAC(p[0], ordered[col], y0);
        y1 = LPVFE_MAC(p[1], ordered[col], y1);
        y2 = LPVFE_MAC(p[2], ordered[col], y2);
      }
      next[row] = LPVFE_MAC(t, LPVFE_MAC(t, y2, y1), y0);
    } else {
      LPVFE_UNROLL
      for (col = constants; col < columns; ++col, p += 2) {
        y0 = LPVFE_MAC(p[0], ordered[col], y0);
        y1 = LPVFE_MAC(p[1], ordered[col], y1);
      }
      next[row] = LPVFE_MAC(t, y1, y0);
    }
  }
  if (segment->mirror) next[a] = -next[a];
}
#endif

#if LPVFE_SCHEDULE_MATRICES
void lpvfe_lpv_schedule(const lpvfe_lpv_design *d, unsigned segment, lpvfe_real rho, lpvfe_real *phi, lpvfe_real *gamma,
                        lpvfe_real *gamma_ramp)
{
  const unsigned n = LPVFE_N(d);
  lpvfe_real r, x[LPVFE_MAX_STATES], previous[3], change[3], next[LPVFE_MAX_STATES];
  unsigned k, row, col;
  if (segment < d->segment_count) {
    k = segment;
    r = lpvfe_clamp(rho, d->grid[d->segments[k].first], d->grid[d->segments[k].last]);
  } else {
    k = lpvfe_lpv_segment(d, rho, &r);
  }
  /* column by column: the update of a unit vector z */
  for (col = 0; col < n + 6u; ++col) {
    unsigned j;
    for (j = 0; j < n; ++j) x[j] = j == col ? LPVFE_C(1) : LPVFE_C(0);
    for (j = 0; j < 3u; ++j) {
      previous[j] = n + j == col ? LPVFE_C(1) : LPVFE_C(0);
      change[j] = n + 3u + j == col ? LPVFE_C(1) : LPVFE_C(0);
    }
    for (j = 0; j < n; ++j) next[j] = LPVFE_C(0);
    if (col < n || (col - n) % 3u < (d->spring.compensate ? LPVFE_INPUTS : 2u)) {
#if LPVFE_SMOOTH_SCHEDULE && LPVFE_TABLE_SCHEDULE
      if (d->smooth) lpvfe_lpv_smooth_update(d, k, r, x, previous, change, next);
      else lpvfe_lpv_table_update(d, k, r, x, previous, change, next);
#elif LPVFE_SMOOTH_SCHEDULE
      lpvfe_lpv_smooth_update(d, k, r, x, previous, change, next);
#else
      lpvfe_lpv_table_update(d, k, r, x, previous, change, next);
#endif
    }
    for (row = 0; row < n; ++row) {
      if (col < n) phi[row * n + col] = next[row];
      else if (col < n + 3u) gamma[row * 3u + col - n] = next[row];
      else gamma_ramp[row * 3u + col - n - 3u] = next[row];
    }
  }
}
#endif

LPVFE_PART const lpvfe_input *lpvfe_lpv_prepare(const lpvfe_lpv_design *d, lpvfe_lpv_state *s, const lpvfe_input *raw)
{
  s->rho = lpvfe_damper_step(&d->damper, &s->damper, raw);
#if LPVFE_NONLINEAR_SPRING
  s->spring_force = lpvfe_spring_force(&d->spring, s->damper.rate.aligned.z_def);
#endif
  return &s->damper.rate.aligned;
}

LPVFE_PART void lpvfe_lpv_finish(const lpvfe_lpv_design *d, lpvfe_lpv_state *s, lpvfe_real zs_ddot, lpvfe_output *out)
{
  const lpvfe_input *sample = &s->damper.rate.aligned;
  const lpvfe_real rho = s->rho; /* the model's own force: only the gain schedule is clamped to the range */
#if LPVFE_TABLE_SCHEDULE
  const unsigned n = LPVFE_N(d);
#endif
  const unsigned a = LPVFE_A(d);
  lpvfe_real input[LPVFE_INPUTS], interval_rho, schedule_rho, scale;
  unsigned col;
  out->z_def_dot = sample->z_def_dot;
  input[0] = sample->z_def;
  input[1] = zs_ddot;
#if LPVFE_NONLINEAR_SPRING
  input[2] = d->spring.compensate ? s->spring_force - d->spring.k_s * sample->z_def : LPVFE_C(0);
#endif
  interval_rho = s->started ? LPVFE_C(0.5) * (s->previous_rho + rho) : rho;
  schedule_rho = lpvfe_clamp(interval_rho, -d->rho_max, d->rho_max);
  /* beyond the design range the edge observer runs on alpha scaled by s = rho / rho_max (exactly 1 inside,
   * so the in-range step is the plain one bit for bit) */
  out->outside_design_range = lpvfe_abs(interval_rho) > d->rho_max;
  scale = out->outside_design_range ? interval_rho / schedule_rho : LPVFE_C(1);
  /* alpha is held in the band |rho| < rho_eps and where the sign of the rate is a coin toss */
  out->alpha_updating = !(d->banded && lpvfe_abs(interval_rho) < d->rho_eps) &&
                        !(d->banded && lpvfe_abs(sample->z_def_dot) < d->rate_freeze);
  if (s->started) {
    lpvfe_real r, change[LPVFE_INPUTS];
#if LPVFE_TABLE_SCHEDULE
    lpvfe_real next[LPVFE_MAX_STATES];
    unsigned row;
#endif
    const unsigned k = lpvfe_lpv_segment(d, schedule_rho, &r);
    const lpvfe_real alpha_before = s->x[a];
    s->x[a] = scale * alpha_before;
    for (col = 0; col < LPVFE_INPUTS; ++col) change[col] = input[col] - s->previous_input[col];
    /* The compact schedule reads x only before it writes the result: it updates x in place. */
#if LPVFE_SMOOTH_SCHEDULE && LPVFE_TABLE_SCHEDULE
    if (d->smooth) {
      lpvfe_lpv_smooth_update(d, k, r, s->x, s->previous_input, change, s->x);
    } else {
      lpvfe_lpv_table_update(d, k, r, s->x, s->previous_input, change, next);
      for (row = 0; row < n; ++row) s->x[row] = next[row];
    }
#elif LPVFE_SMOOTH_SCHEDULE
    lpvfe_lpv_smooth_update(d, k, r, s->x, s->previous_input, change, s->x);
#else
    lpvfe_lpv_table_update(d, k, r, s->x, s->previous_input, change, next);
    for (row = 0; row < n; ++row) s->x[row] = next[row];
#endif
    /* in the band the table's alpha row is the identity row in exact arithmetic: hold alpha bit for bit */
    s->x[a] = out->alpha_updating ? s->x[a] / scale : alpha_before;
    /* The projection onto [alpha_min, alpha_max] bounds alpha_hat where the data cannot (a damper that sticks
     * and slips feeds the update a wrong model force). With the banded design's P block-diagonal in (rest,
     * alpha), clamping alpha is the projection in P's metric: V(e) = e'Pe never grows by it while the true
     * alpha is inside the interval, so the decay guarantee stands (docs/estimation.md). */
    if (d->alpha_min <= d->alpha_max) s->x[a] = lpvfe_clamp(s->x[a], d->alpha_min, d->alpha_max);
  }
  s->started = 1;
  for (col = 0; col < LPVFE_INPUTS; ++col) s->previous_input[col] = input[col];
  s->previous_rho = rho;
  out->rho = rho;
  s->alpha_filtered = d->output_decay * s->alpha_filtered + d->output_gain * s->x[a];
  out->alpha_hat = s->alpha_filtered;
}

/* ---- Excitation gate: a ring of bits, was alpha updated at that sample ---------------------------------- */
unsigned long lpvfe_gate_ring_bytes(const lpvfe_gate_design *d) { return (d->window + 7u) / 8u; }

/* The ring needs no clearing: every bit is written before the window is full, and only then read. */
LPVFE_PART void lpvfe_gate_reset(lpvfe_gate_state *s)
{
  s->next = s->filled = s->excited_count = 0;
  s->available = 0;
}

LPVFE_PART int lpvfe_gate_step(const lpvfe_gate_design *d, lpvfe_gate_state *s, unsigned char *ring, int alpha_updating)
{
  const unsigned long byte = s->next / 8u;
  const unsigned char bit = (unsigned char)(1u << (s->next % 8u));
  if (s->filled == d->window) {
    if (ring[byte] & bit) --s->excited_count;
  } else {
    ++s->filled;
  }
  if (alpha_updating) {
    ring[byte] = (unsigned char)(ring[byte] | bit);
    ++s->excited_count;
  } else {
    ring[byte] = (unsigned char)(ring[byte] & (unsigned char)~bit);
  }
  s->next = (s->next + 1u) % d->window;
  /* min_excited is the smallest integer count >= min_excited_fraction x window */
  s->available = s->filled == d->window && s->excited_count >= d->min_excited;
  return s->available;
}

/* ---- Persistence counters of one threshold ----------------------------------------------------------- */
LPVFE_PART void lpvfe_counters_reset(lpvfe_counters_state *s)
{
  s->above = s->below = 0;
  s->loss_sum = LPVFE_C(0);
  s->active = 0;
  s->severity = LPVFE_C(0);
}

LPVFE_PART void lpvfe_counters_step(const lpvfe_counters_design *d, lpvfe_counters_state *s, lpvfe_real loss)
{
  if (loss > d->threshold) {
    s->loss_sum = s->above == 0u ? loss : s->loss_sum + loss;
    ++s->above;
  } else {
    s->above = 0;
  }
  s->below = loss < d->clear ? s->below + 1u : 0u;
  if (!s->active && s->above >= d->persistence) {
    s->active = 1;
    s->severity = s->loss_sum / (lpvfe_real)s->above;
  } else if (s->active && s->below >= d->persistence) {
    s->active = 0;
    s->severity = LPVFE_C(0);
  } else if (s->active && s->above > 0u) {
    s->severity = s->loss_sum / (lpvfe_real)s->above;
  }
}

/* ---- Verdict: the alarm and its mirror about alpha = 1 behind one gate --------------------------------- */
LPVFE_PART void lpvfe_verdict_reset(lpvfe_verdict_state *s)
{
  lpvfe_gate_reset(&s->gate);
  lpvfe_counters_reset(&s->loss);
  lpvfe_counters_reset(&s->excess);
}

LPVFE_PART void lpvfe_verdict_step(const lpvfe_verdict_design *d, lpvfe_verdict_state *s, unsigned char *ring, lpvfe_real alpha_hat,
                        int alpha_updating, lpvfe_output *out)
{
  if (lpvfe_gate_step(&d->gate, &s->gate, ring, alpha_updating)) {
    /* counters hold while the gate is closed: a held alpha_hat is no new evidence */
    lpvfe_counters_step(&d->loss, &s->loss, LPVFE_C(1) - alpha_hat);
    /* 1 - (2 - alpha_hat) = alpha_hat - 1, judged like a loss, as the library's second alarm on 2 - alpha_hat */
    lpvfe_counters_step(&d->excess, &s->excess, LPVFE_C(1) - (LPVFE_C(2) - alpha_hat));
  }
  out->alarm_active = s->loss.active;
  out->verdict_available = s->gate.available;
  out->severity = s->loss.severity;
  /* precedence: degraded > model_mismatch > not_excited > healthy */
  if (s->loss.active) {
    out->verdict = LPVFE_VERDICT_DEGRADED;
  } else if (s->excess.active) {
    out->verdict = LPVFE_VERDICT_MODEL_MISMATCH;
  } else if (!s->gate.available) {
    out->verdict = LPVFE_VERDICT_NOT_EXCITED;
  } else {
    out->verdict = LPVFE_VERDICT_HEALTHY;
  }
}

/* ---- The whole estimator ------------------------------------------------------------------------------- */
void lpvfe_estimator_reset(const lpvfe_estimator_design *d, lpvfe_estimator_state *s)
{
  lpvfe_lpv_reset(&d->lpv, &s->lpv);
  lpvfe_verdict_reset(&s->verdict);
}

void lpvfe_estimator_step(const lpvfe_estimator_design *d, lpvfe_estimator_state *s, unsigned char *ring,
                          const lpvfe_input *in, lpvfe_output *out)
{
  const lpvfe_input *aligned = lpvfe_lpv_prepare(&d->lpv, &s->lpv, in);
  lpvfe_lpv_finish(&d->lpv, &s->lpv, aligned->zs_ddot, out);
  lpvfe_verdict_step(&d->verdict, &s->verdict, ring, out->alpha_hat, out->alpha_updating, out);
}
