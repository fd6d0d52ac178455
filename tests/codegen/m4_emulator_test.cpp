// The generated float estimator on an emulated Cortex-M4 (QEMU's mps2-an386; the harness is in
// tests/codegen/m4/): built with the embedded toolchain and the plain flags of docs/embedded.md, it computes
// the same alpha_hat as the same code built for the host, bit for bit, and within 1e-4 of the library's
// double estimator; and its instructions per step are counted (SysTick, calibrated on a loop of known length)
// and printed: an instruction count on an emulator, not cycles on silicon.
#include <gtest/gtest.h>

#include <cstring>
#include <regex>
#include <sstream>

#include "codegen_test_support.h"

namespace lpvfe::codegen::testing {
namespace {

// The harness's samples as a C table of floats: each value rounded to float exactly as the host driver and
// the library (as_float) receive it.
std::string inputTable(const io::TimeSeries& run) {
  const auto& z = run.column("z_def");
  const auto& a = run.column("zs_ddot");
  const auto& d = run.column("d_c");
  std::ostringstream out;
  out << "#define LPVFE_M4_SAMPLES " << z.size() << "u\nstatic const float lpvfe_m4_inputs[][3] = {\n";
  char line[128];
  for (std::size_t k = 0; k < z.size(); ++k) {
    std::snprintf(line, sizeof line, "{%.9gf, %.9gf, %.9gf},\n", static_cast<double>(static_cast<float>(z[k])),
                  static_cast<double>(static_cast<float>(a[k])), static_cast<double>(static_cast<float>(d[k])));
    out << line;
  }
  out << "};\n";
  return out.str();
}

TEST(GeneratedObserverOnCortexM4, MatchesTheHostBitForBitAndCountsItsInstructions) {
  Scratch scratch;
  ASSERT_TRUE(haveTool("arm-none-eabi-gcc", scratch));
  if (shell("command -v qemu-system-arm", scratch).exit_code != 0) {
    GTEST_SKIP() << "qemu-system-arm is not installed (scripts/setup.sh installs it; CI runs this test)";
  }
  const Logged& l = logged("paper-appendix-a", 8.0);
  CodegenOptions options;
  options.precision = Precision::kFloat;
  const GeneratedObserver generated = generateObserver(*l.gains, options);
  ASSERT_TRUE(buildDriver(generated, scratch, "host"));
  const Outputs host = runDriver(scratch, "host", sensorText(l.run, "", false));
  const Outputs library = runLibrary(*l.gains, l.run, "", false, true);

  const auto dir = scratch.path() / "m4";
  std::filesystem::create_directories(dir);
  writeObserver(generated, dir.string());
  std::ofstream(dir / "m4_inputs.h") << inputTable(l.run);
  const std::string harness = std::string(LPVFE_SOURCE_DIR) + "/tests/codegen/m4/";
  std::ostringstream command;  // the flags of docs/embedded.md, linked with newlib's semihosting (rdimon)
  command << "arm-none-eabi-gcc -std=c99 -Wall -Wextra -Werror -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
          << " -O2 --specs=rdimon.specs -nostartfiles -T '" << harness << "mps2_an386.ld' -I'" << dir.string() << "' '"
          << harness << "m4_startup.c' '" << harness << "m4_harness.c' '" << (dir / kSourceName).string() << "' '"
          << (dir / kKernelSourceName).string() << "' -o '" << (dir / "harness.elf").string() << "'";
  const ShellResult build = shell(command.str(), scratch);
  ASSERT_EQ(build.exit_code, 0) << build.output;
  if (const char* keep = std::getenv("LPVFE_M4_KEEP")) {  // a copy of the files, to measure by hand
    std::filesystem::copy(dir, keep, std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  }
  std::ostringstream emulate;
  emulate << "timeout 300 qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none"
          << " -semihosting-config enable=on,target=native -icount shift=0 -kernel '" << (dir / "harness.elf").string() << "'";
  const ShellResult run = shell(emulate.str(), scratch);
  ASSERT_EQ(run.exit_code, 0) << run.output.substr(0, 2000);

  std::istringstream lines(run.output);
  std::string line;
  std::vector<float> emulated;
  std::vector<int> verdicts;
  unsigned long long ticks = 0;
  unsigned long empty = 0, calibration = 0, samples = 0;
  const std::regex alpha_line(R"(alpha (\d+) ([0-9a-f]{8}) (\d+))");
  const std::regex cost_line(R"(ticks (\d+) empty (\d+)/1000 calibration (\d+)/2000000 samples (\d+))");
  std::smatch m;
  while (std::getline(lines, line)) {
    if (std::regex_match(line, m, alpha_line)) {
      const std::uint32_t bits = static_cast<std::uint32_t>(std::stoul(m[2].str(), nullptr, 16));
      float value;
      std::memcpy(&value, &bits, sizeof value);
      emulated.push_back(value);
      verdicts.push_back(std::stoi(m[3].str()));
    } else if (std::regex_match(line, m, cost_line)) {
      ticks = std::stoull(m[1].str());
      empty = std::stoul(m[2].str());
      calibration = std::stoul(m[3].str());
      samples = std::stoul(m[4].str());
    }
  }
  ASSERT_EQ(emulated.size(), host.alpha_hat.size());
  ASSERT_EQ(emulated.size(), library.alpha_hat.size());
  int differing = 0;
  double library_error = 0.0;
  for (std::size_t k = 0; k < emulated.size(); ++k) {
    differing += static_cast<double>(emulated[k]) != host.alpha_hat[k] || verdicts[k] != host.verdict[k];
    library_error = std::max(library_error, std::abs(static_cast<double>(emulated[k]) - library.alpha_hat[k]));
  }
  EXPECT_EQ(differing, 0) << "samples where the Cortex-M4 and the host float builds differ";
  EXPECT_LE(library_error, 1e-4);
  EXPECT_LT(*std::min_element(emulated.begin(), emulated.end()), 0.95f) << "the run should show the fault";

  // 1 tick of the 25 MHz SysTick is 40 instructions at icount shift=0; the known loop says how many here.
  ASSERT_GT(calibration, 0u);
  const double instructions_per_tick = 2e6 / static_cast<double>(calibration);
  EXPECT_NEAR(instructions_per_tick, 40.0, 1.0) << "the emulator's clocks are not the ones this count assumes";
  const double per_step = (static_cast<double>(ticks) - static_cast<double>(empty) / 1000.0 * static_cast<double>(samples)) *
                          instructions_per_tick / static_cast<double>(samples);
  std::printf("[m4] %lu samples on qemu mps2-an386: %.0f instructions per step (emulated, -icount shift=0; %llu SysTick "
              "ticks, %.1f instructions per tick); max |alpha_hat - library| %.2g; bit-identical to the host float build\n",
              samples, per_step, ticks, instructions_per_tick, library_error);
  ::testing::Test::RecordProperty("m4_instructions_per_step", std::to_string(per_step));
  // Every counted flop is at least one instruction: a smaller count means the timing window missed the step.
  EXPECT_GT(per_step, static_cast<double>(generated.flops.total()));
}

// The targets of docs/embedded.md on the default design (the Soben car, 7 states, banded, compact schedule),
// float, with the plain flags: flash (text of both .c files) <= 4096 B, the state struct <= 512 B, no call
// into any library.
TEST(GeneratedObserverOnCortexM4, FitsFourKilobytesOfFlashAndHalfAKilobyteOfState) {
  Scratch scratch;
  if (shell("command -v arm-none-eabi-gcc && command -v arm-none-eabi-size && command -v arm-none-eabi-nm", scratch).exit_code != 0) {
    GTEST_SKIP() << "arm-none-eabi-gcc (binutils) is not installed: the Cortex-M4 sizes are not measured";
  }
  const Logged& l = logged("paper-appendix-a", 8.0);
  CodegenOptions options;
  options.precision = Precision::kFloat;
  const auto dir = scratch.path() / "m4";
  std::filesystem::create_directories(dir);
  const GeneratedObserver generated = generateObserver(*l.gains, options);
  // The float build's sums of products are fmaf calls (LPVFE_FMA): GCC must inline them (the nm check below
  // finds no fmaf), and a hosted build links -lm for them.
  EXPECT_NE(generated.config.find("#define LPVFE_FMA 1"), std::string::npos);
  EXPECT_TRUE(generated.needs_math_library);
  writeObserver(generated, dir.string());
  const std::string flags = "arm-none-eabi-gcc -std=c99 -Wall -Wextra -Werror -pedantic -mcpu=cortex-m4 -mthumb "
                            "-mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -c ";
  const std::regex sizes(R"(\n\s*(\d+)\s+(\d+)\s+(\d+)\s+(\d+))");
  long text[2] = {0, 0}, data = 0, bss = 0;
  int f = 0;
  for (const std::string file : {"lpvfe_kernel", "lpvfe_observer"}) {
    const auto object = dir / (file + ".o");
    std::ostringstream command;
    command << flags << "'" << (dir / (file + ".c")).string() << "' -o '" << object.string() << "' && arm-none-eabi-size '"
            << object.string() << "'";
    const ShellResult r = shell(command.str(), scratch);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m, sizes)) << r.output;
    text[f++] = std::stol(m[1]);
    data += std::stol(m[2]);
    bss += std::stol(m[3]);
    const ShellResult undefined = shell("arm-none-eabi-nm -u '" + object.string() + "'", scratch);
    std::istringstream symbols(undefined.output);
    for (std::string kind, symbol; symbols >> kind >> symbol;) {
      EXPECT_EQ(symbol.rfind("lpvfe_estimator_", 0), 0u) << file << ".o calls " << symbol;
    }
  }
  std::ofstream(dir / "probe.c") << "#include \"lpvfe_observer.h\"\nlpvfe_observer lpvfe_probe;\n";
  std::ostringstream probe;
  probe << flags << "-I'" << dir.string() << "' '" << (dir / "probe.c").string() << "' -o '" << (dir / "probe.o").string()
        << "' && arm-none-eabi-size '" << (dir / "probe.o").string() << "'";
  const ShellResult p = shell(probe.str(), scratch);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(p.output, m, sizes)) << p.output;
  const long state = std::stol(m[3]);
  std::printf("[m4] default design, float, -O2: flash %ld B (kernel %ld + data %ld; target 4096), data %ld, bss %ld, "
              "state (sizeof lpvfe_observer) %ld B (target 512)\n",
              text[0] + text[1] + data, text[0], text[1], data, bss, state);
  ::testing::Test::RecordProperty("m4_flash", std::to_string(text[0] + text[1] + data));
  ::testing::Test::RecordProperty("m4_state", std::to_string(state));
  EXPECT_LE(text[0] + text[1] + data, 4096);
  EXPECT_EQ(bss, 0);
  EXPECT_LE(state, 512);
}

}  // namespace
}  // namespace lpvfe::codegen::testing
