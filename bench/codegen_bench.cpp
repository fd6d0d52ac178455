// The generated C estimator (lpvfe codegen): host nanoseconds per lpvfe_observer_step of the double and the
// float version, beside the library's LpvObserver + FaultAlarm on the same samples; the Cortex-M4 object's
// flash and RAM and the flop count per step as counters.
//
// At start-up the benchmark designs the default observer, generates both versions, compiles each with
// `gcc -std=c99 -O2 -shared -fPIC` (plus a three-function shim) into a shared object in a temporary
// directory and dlopen()s it; each is also compiled with arm-none-eabi-gcc -mcpu=cortex-m4 -mfpu=fpv4-sp-d16
// -mfloat-abi=hard -O2 and measured with arm-none-eabi-size (counters m4_text, m4_data, m4_bss: 0 when the
// toolchain is missing). Inputs: a sine road's deflection and acceleration, d_c = 0.3, cycled.
#include <benchmark/benchmark.h>
#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lpvfe/codegen/observer_codegen.h"
#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "bench_design.h"

namespace {

const lpvfe::io::GainsFile& gains() { return lpvfe::bench::defaultBenchGains(); }

// One period of samples at 1 kHz, reused.
struct Samples {
  std::vector<double> z_def, zs_ddot;
  Samples() {
    for (int k = 0; k < 1000; ++k) {
      const double t = 1e-3 * k;
      z_def.push_back(0.005 * std::sin(37.7 * t));
      zs_ddot.push_back(2.0 * std::cos(37.7 * t));
    }
  }
};
const Samples& samples() {
  static const Samples s;
  return s;
}

constexpr const char* kShim = R"(#include <stddef.h>
#include "lpvfe_observer.h"
size_t bench_state_size(void);
void bench_init(void *state);
double bench_step(void *state, double z_def, double zs_ddot, double d_c);
size_t bench_state_size(void) { return sizeof(lpvfe_observer); }
void bench_init(void *state) { lpvfe_observer_init((lpvfe_observer *)state); }
double bench_step(void *state, double z_def, double zs_ddot, double d_c)
{
  lpvfe_observer_input in;
  lpvfe_observer_output out;
  in.z_def = (lpvfe_real)z_def;
  in.zs_ddot = (lpvfe_real)zs_ddot;
  in.d_c = (lpvfe_real)d_c;
  in.has_z_def_dot = 0;
  in.z_def_dot = 0;
  lpvfe_observer_step((lpvfe_observer *)state, &in, &out);
  return (double)out.alpha_hat + (double)out.alarm_active;
}
)";

struct Compiled {
  std::size_t (*state_size)() = nullptr;
  void (*init)(void*) = nullptr;
  double (*step)(void*, double, double, double) = nullptr;
  int flops = 0;
  long m4_text = 0, m4_data = 0, m4_bss = 0;
};

int run(const std::string& command) { return std::system(command.c_str()); }

Compiled& compiled(lpvfe::codegen::Precision precision) {
  static Compiled versions[2];
  static bool built[2] = {false, false};
  const int i = precision == lpvfe::codegen::Precision::kFloat ? 1 : 0;
  if (built[i]) return versions[i];
  built[i] = true;
  const auto dir = std::filesystem::temp_directory_path() / ("lpvfe-codegen-bench-" + std::to_string(::getpid()) + "-" + std::to_string(i));
  std::filesystem::create_directories(dir);
  lpvfe::codegen::CodegenOptions options;
  options.precision = precision;
  const lpvfe::codegen::GeneratedObserver generated = lpvfe::codegen::generateObserver(gains(), options);
  lpvfe::codegen::writeObserver(generated, dir.string());
  std::ofstream(dir / "shim.c") << kShim;
  const std::string d = "'" + dir.string() + "/";
  if (run("gcc -std=c99 -O2 -fPIC -shared -I" + d + "' " + d + "shim.c' " + d + "lpvfe_observer.c' " + d + "lpvfe_kernel.c' -Wl,-Bsymbolic -o " + d + "observer.so' -lm") != 0) {
    throw std::runtime_error("codegen_bench: gcc failed on the generated code in " + dir.string());
  }
  void* handle = dlopen((dir / "observer.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw std::runtime_error(std::string("codegen_bench: dlopen: ") + dlerror());
  Compiled& c = versions[i];
  c.state_size = reinterpret_cast<std::size_t (*)()>(dlsym(handle, "bench_state_size"));
  c.init = reinterpret_cast<void (*)(void*)>(dlsym(handle, "bench_init"));
  c.step = reinterpret_cast<double (*)(void*, double, double, double)>(dlsym(handle, "bench_step"));
  c.flops = generated.flops.total();
  // Both files (the data and the kernel) in one object, so one size line covers them.
  std::ofstream(dir / "m4.c") << "#include \"lpvfe_observer.c\"\n#include \"lpvfe_kernel.c\"\n";
  if (run("arm-none-eabi-gcc -std=c99 -ffreestanding -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -c " + d +
          "m4.c' -I" + d + "' -o " + d + "m4.o' && arm-none-eabi-size " + d + "m4.o' > " + d + "size.txt'") == 0) {
    std::ifstream in(dir / "size.txt");
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    std::smatch m;
    if (std::regex_search(s, m, std::regex(R"(\n\s*(\d+)\s+(\d+)\s+(\d+))"))) {
      c.m4_text = std::stol(m[1]);
      c.m4_data = std::stol(m[2]);
      c.m4_bss = std::stol(m[3]);
    }
  }
  return c;
}

void BM_GeneratedStep(benchmark::State& state, lpvfe::codegen::Precision precision) {
  const Compiled& c = compiled(precision);
  std::vector<unsigned char> storage(c.state_size() + 16);
  void* observer = storage.data();
  c.init(observer);
  const Samples& s = samples();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.step(observer, s.z_def[k], s.zs_ddot[k], 0.3));
    k = k + 1 == s.z_def.size() ? 0 : k + 1;
  }
  state.counters["flops_per_step"] = c.flops;
  state.counters["state_bytes"] = static_cast<double>(c.state_size());
  state.counters["m4_text"] = static_cast<double>(c.m4_text);
  state.counters["m4_data"] = static_cast<double>(c.m4_data);
  state.counters["m4_bss"] = static_cast<double>(c.m4_bss);
}

// The library on the same samples, with its alarm: what the generated code replaces.
void BM_LibraryStep(benchmark::State& state) {
  lpvfe::estimation::LpvObserver observer(gains());
  lpvfe::estimation::FaultAlarm alarm({}, gains().sample_time);
  const Samples& s = samples();
  std::size_t k = 0;
  for (auto _ : state) {
    const lpvfe::estimation::SensorSample sample{s.z_def[k], s.zs_ddot[k], 0.3};
    const lpvfe::estimation::EstimatorOutput out = observer.step(sample);
    benchmark::DoNotOptimize(alarm.step(out.alpha_hat, out.alpha_updating));
    k = k + 1 == s.z_def.size() ? 0 : k + 1;
  }
}

BENCHMARK_CAPTURE(BM_GeneratedStep, double, lpvfe::codegen::Precision::kDouble);
BENCHMARK_CAPTURE(BM_GeneratedStep, float, lpvfe::codegen::Precision::kFloat);
BENCHMARK(BM_LibraryStep);

}  // namespace

BENCHMARK_MAIN();
