/* lpvfe_config.h for the C++ library's build of the run-time kernel (lpvfe_kernel.h).
 *
 * The library compiles lpvfe_kernel.c with this file: double precision, <math.h> available (a damper with a
 * smooth sign or beta2 != 1), and array bounds large enough for any gains file and options the library
 * accepts. `lpvfe codegen` writes its own lpvfe_config.h beside the same kernel files instead, with the
 * precision it was asked for and the bounds of the one design it generates (docs/embedded.md). */
#ifndef LPVFE_CONFIG_H
#define LPVFE_CONFIG_H

#define LPVFE_FLOAT 0           /* 0: lpvfe_real is double; 1: float */
#define LPVFE_USE_MATH 1        /* 1: tanh/pow for a smooth sign or beta2 != 1 (links libm) */
#define LPVFE_MAX_STATES 7      /* observer states (estimation::LpvObserver::kMaxStates) */
#define LPVFE_MAX_RATE_WINDOW 31 /* samples of the centred rate fit (estimation::RateEstimator::kMaxWindow) */

#endif /* LPVFE_CONFIG_H */
