#pragma once
// Embedded C code generation: the complete run-time estimator of a gains file as C99 for a microcontroller
// (docs/embedded.md), in five files:
//   lpvfe_kernel.h, lpvfe_kernel.c  the run-time kernel (src/kernel), byte for byte the files the library
//                                    compiles and wraps (embedded in this binary at build time)
//   lpvfe_config.h                   the kernel's configuration: float or double, <math.h> or not, array bounds
//                                    of this design (so the state has no unused room)
//   lpvfe_observer.h, .c             the data: the gains as const tables and every option as a constant in one
//                                    `static const lpvfe_estimator_design`, and the API (init, reset, step)
// The generator emits only data: the constants are the library's own (read from the kernel designs that
// estimation::LpvObserver and estimation::FaultVerdict build), printed so that they read back as the same
// doubles (or the nearest floats with --float). The double version therefore runs the library's arithmetic
// on the library's numbers: alpha_hat is equal bit for bit (tests/codegen). Fixed-size arrays, no malloc,
// static const tables, a caller-owned state struct; <math.h> only when the damper model needs tanh (smooth
// sign) or pow (beta2 != 1), and for fmaf in the float version (docs/embedded.md).
//
// The run-time options (rate estimate, rate hold, output low-pass, alarm) are the library's defaults unless
// given: the CLI's `codegen` uses the same defaults as `estimate` and `simulate`.
#include <string>
#include <vector>
#include <utility>

#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/gains_file.h"

namespace lpvfe::codegen {

enum class Precision { kDouble, kFloat };

struct CodegenOptions {
  Precision precision = Precision::kDouble;
  estimation::LpvObserverOptions observer;  // its filter.sample_time is the gains file's, as in LpvObserver
  estimation::AlarmOptions alarm;
  double mismatch_threshold = estimation::VerdictOptions{}.mismatch_threshold;  // the verdict's (fault_verdict.h)
  // Compile the kernel's measured-rate path (lpvfe_input.has_z_def_dot = 1 honoured; `lpvfe codegen --measured-rate`).
  // false (the default: 36 B less state per damper on a Cortex-M4): the generated
  // code always estimates the rate and ignores has_z_def_dot (its state holds no measured rates).
  bool measured_rate = false;
};

// Floating-point operations (add, subtract, multiply, divide) of one lpvfe_observer_step on its most
// expensive path (the observer started, alpha updating, the alarm's verdict available), per block of the
// generated code; tanh/pow calls are counted apart (math_calls).
struct FlopCount {
  struct Block {
    std::string name;
    int flops = 0;
    int math_calls = 0;
  };
  std::vector<Block> blocks;
  int total() const;
  int mathCalls() const;
};

struct GeneratedObserver {
  std::string header;  // lpvfe_observer.h
  std::string source;  // lpvfe_observer.c
  std::string config;  // lpvfe_config.h
  std::string kernel_header;  // lpvfe_kernel.h, as compiled into the library
  std::string kernel_source;  // lpvfe_kernel.c, as compiled into the library
  // Every file with its name, in the order writeObserver writes them.
  std::vector<std::pair<std::string, const std::string*>> files() const;
  FlopCount flops;
  std::size_t table_bytes = 0;  // const data of the generated tables (rho grid, Phi, Gamma, GammaRamp, segments)
  bool needs_math_library = false;  // <math.h> (tanh, pow, or float's fmaf) is used: link with -lm on a hosted target
};

inline constexpr const char* kHeaderName = "lpvfe_observer.h";
inline constexpr const char* kSourceName = "lpvfe_observer.c";
inline constexpr const char* kConfigName = "lpvfe_config.h";
inline constexpr const char* kKernelHeaderName = "lpvfe_kernel.h";
inline constexpr const char* kKernelSourceName = "lpvfe_kernel.c";

// Throws lpvfe::InputError naming the gains file and the field when the file cannot be generated: a table
// inconsistent with its model, a non-finite number, a spring or damper model the generator does not know.
GeneratedObserver generateObserver(const io::GainsFile& gains, const CodegenOptions& options = {});

// Writes the five files into `directory`, each atomically (io/atomic_file.h); if a write fails the files
// already written are removed again, so the directory never holds a mismatched set. InputError if
// `directory` does not exist or is not writable.
void writeObserver(const GeneratedObserver& generated, const std::string& directory);

}  // namespace lpvfe::codegen
