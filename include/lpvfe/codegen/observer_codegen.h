#pragma once
// Embedded C code generation: the complete run-time estimator of a gains file (the online damper model with
// its derivative filter, the spring compensation, the LPV observer with its frozen band and rate hold, the
// output low-pass and the fault alarm) as two C99 files, lpvfe_observer.h and lpvfe_observer.c, for a
// microcontroller (docs/embedded.md).
//
// The generated code is a transliteration of the library's classes, one generator function per class
// (observer_codegen.cpp), with every design constant baked in as a literal that reads back as the library's
// double (or the nearest float with --float): the double version reproduces estimation::LpvObserver and
// estimation::FaultAlarm to rounding (tests/codegen). It has fixed-size arrays, no malloc, static const
// tables and a caller-owned state struct; it includes only <stdint.h> (a freestanding header), and
// <math.h> only when the damper model needs tanh (smooth sign) or pow (beta2 != 1).
//
// The run-time options (derivative filter, rate hold, output low-pass, alarm) are the library's defaults
// unless given: the CLI's `codegen` uses the same defaults as `estimate` and `simulate`.
#include <string>
#include <vector>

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
  FlopCount flops;
  std::size_t table_bytes = 0;  // const data of the generated tables (rho grid, Phi, Gamma, GammaRamp)
  bool needs_math_library = false;  // <math.h> (tanh or pow) is used: link with -lm on a hosted target
};

inline constexpr const char* kHeaderName = "lpvfe_observer.h";
inline constexpr const char* kSourceName = "lpvfe_observer.c";

// Throws lpvfe::InputError naming the gains file and the field when the file cannot be generated: a table
// inconsistent with its model, a non-finite number, a spring or damper model the generator does not know.
GeneratedObserver generateObserver(const io::GainsFile& gains, const CodegenOptions& options = {});

// Writes `directory`/lpvfe_observer.h and .c, each atomically (io/atomic_file.h); if the second write fails
// the first file is removed again, so the directory never holds a mismatched pair. InputError if
// `directory` does not exist or is not writable.
void writeObserver(const GeneratedObserver& generated, const std::string& directory);

}  // namespace lpvfe::codegen
