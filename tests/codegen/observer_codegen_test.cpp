// The generated C estimator: the kernel it ships is byte for byte the one the library compiles, it compiles as
// strict C99 on the host and for a Cortex-M4 (sizes reported), it reproduces the library's LpvObserver +
// FaultVerdict on the paper scenarios' logged sensors (double bit for bit: the same kernel on the same
// numbers; float to 1e-3), through every branch of the damper and spring models, and unusable gains are refused.
#include <gtest/gtest.h>

#include <array>
#include <regex>

#include "codegen_test_support.h"
#include "lpvfe/error.h"

namespace lpvfe::codegen::testing {
namespace {

constexpr double kDuration = 8.0;  // s of each paper scenario (faults moved to 4 s): quick under ASan

GeneratedObserver generate(const io::GainsFile& gains, Precision precision) {
  CodegenOptions options;
  options.precision = precision;
  return generateObserver(gains, options);
}

void expectMatches(const std::string& scenario, Precision precision, double tolerance) {
  const Logged& l = logged(scenario, kDuration);
  Scratch scratch;
  const std::string name = precision == Precision::kFloat ? "float" : "double";
  ASSERT_TRUE(haveTool("gcc", scratch));
  ASSERT_TRUE(buildDriver(generate(*l.gains, precision), scratch, name));
  for (const std::string& suffix : l.suffixes) {
    // The float version reads float sensors: the library gets the same (float-rounded) samples.
    const Outputs library = runLibrary(*l.gains, l.run, suffix, false, precision == Precision::kFloat);
    const Outputs generated = runDriver(scratch, name, sensorText(l.run, suffix, false));
    const Comparison c = compare(library, generated);
    std::printf("[codegen] %s%s %s: max |alpha_hat diff| %.3g, max |rho diff| %.3g N, alarm mismatches %d, "
                "updating mismatches %d (of %zu samples)\n",
                scenario.c_str(), suffix.c_str(), name.c_str(), c.alpha, c.rho, c.alarm_mismatches, c.updating_mismatches,
                library.alpha_hat.size());
    ::testing::Test::RecordProperty(scenario + suffix + "_" + name + "_max_alpha_diff", std::to_string(c.alpha));
    EXPECT_LE(c.alpha, tolerance) << scenario << suffix;
    // The alarm and hold decisions: identical in double; in float a rounding may flip a comparison that sits
    // on its threshold for a sample or two.
    if (precision == Precision::kDouble) {
      EXPECT_EQ(c.alarm_mismatches, 0) << scenario << suffix;
      EXPECT_EQ(c.updating_mismatches, 0) << scenario << suffix;
      EXPECT_EQ(c.verdict_mismatches, 0) << scenario << suffix;
      EXPECT_EQ(c.severity, 0.0) << scenario << suffix;
      EXPECT_EQ(c.rho, 0.0) << scenario << suffix;
    } else {
      EXPECT_LE(c.updating_mismatches, static_cast<int>(library.alpha_hat.size() / 200)) << scenario << suffix;
      EXPECT_LE(c.alarm_mismatches, 50) << scenario << suffix;  // at most 50 ms of alarm-edge shift
      EXPECT_LE(c.verdict_mismatches, 50) << scenario << suffix;
    }
    // The runs must exercise the estimator: alpha moves off 1 and the hold engages somewhere.
    const double lowest = *std::min_element(library.alpha_hat.begin(), library.alpha_hat.end());
    if (suffix.empty() || suffix == "_fl") {
      EXPECT_LT(lowest, 0.95) << scenario << suffix << ": the fault should show";
    }
  }
}

TEST(GeneratedObserver, DoubleVersionMatchesTheLibraryOnPaperSim) { expectMatches("paper-sim", Precision::kDouble, 0.0); }
TEST(GeneratedObserver, DoubleVersionMatchesTheLibraryOnPaperAppendixA) {
  expectMatches("paper-appendix-a", Precision::kDouble, 0.0);
}
TEST(GeneratedObserver, DoubleVersionMatchesTheLibraryOnPaperBenchEveryCorner) {
  expectMatches("paper-bench", Precision::kDouble, 0.0);
}
TEST(GeneratedObserver, FloatVersionMatchesTheLibraryOnPaperSim) { expectMatches("paper-sim", Precision::kFloat, 1e-3); }
TEST(GeneratedObserver, FloatVersionMatchesTheLibraryOnPaperAppendixA) {
  expectMatches("paper-appendix-a", Precision::kFloat, 1e-3);
}
TEST(GeneratedObserver, FloatVersionMatchesTheLibraryOnPaperBenchEveryCorner) {
  expectMatches("paper-bench", Precision::kFloat, 1e-3);
}

// The verdict (estimation/fault_verdict.h) in the generated code, through all four codes: the Appendix-A
// sensors with the chassis acceleration scaled by 1.4 (a damper that reads stronger than its model: alpha_hat
// above 1.1 before the fault, model_mismatch) and as logged (healthy, then degraded after the fault), each
// starting not_excited while the excitation window fills.
TEST(GeneratedObserver, VerdictMatchesTheLibraryThroughEveryCode) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  Scratch scratch;
  ASSERT_TRUE(haveTool("gcc", scratch));
  ASSERT_TRUE(buildDriver(generate(*l.gains, Precision::kDouble), scratch, "verdict"));
  io::TimeSeries strong;
  strong.add("z_def", l.run.column("z_def"));
  std::vector<double> acceleration = l.run.column("zs_ddot");
  for (double& a : acceleration) a *= 1.4;
  strong.add("zs_ddot", acceleration);
  strong.add("d_c", l.run.column("d_c"));
  std::array<int, estimation::kVerdictCount> seen{};
  for (const io::TimeSeries* run : std::array<const io::TimeSeries*, 2>{&l.run, &strong}) {
    const Outputs library = runLibrary(*l.gains, *run, "", false);
    const Outputs generated = runDriver(scratch, "verdict", sensorText(*run, "", false));
    const Comparison c = compare(library, generated);
    EXPECT_EQ(c.verdict_mismatches, 0);
    EXPECT_EQ(c.alpha, 0.0);
    for (int v : library.verdict) ++seen[static_cast<std::size_t>(v)];
  }
  for (int code = 0; code < estimation::kVerdictCount; ++code) {
    EXPECT_GT(seen[static_cast<std::size_t>(code)], 0)
        << estimation::toString(static_cast<estimation::Verdict>(code)) << " never reached: the test would not see it";
  }
}

// The other branches: a measured rate, a cubic spring with bump stops (the known force u), a smooth sign
// (tanh), beta2 != 1 (pow), the paper-vertex schedule (no band), and reset() restarting bit for bit.
TEST(GeneratedObserver, EveryModelBranchMatchesTheLibraryAndResetRestartsExactly) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  Scratch scratch;
  ASSERT_TRUE(haveTool("gcc", scratch));
  struct Variant {
    std::string name;
    bool measured_rate;
    std::function<void(io::GainsFile&)> change;
  };
  const std::vector<Variant> variants = {
      {"measured-rate", true, [](io::GainsFile&) {}},  // generated with CodegenOptions::measured_rate
      {"nonlinear-spring", false,
       [](io::GainsFile& g) {
         g.vehicle.spring.k_s3 = 2e6;          // N/m^3: +10 % stiffness at 8 mm
         g.vehicle.spring.bump_stop_gap = 0.008;  // m: engaged at the deflection peaks (~9.5 mm)
         g.vehicle.spring.bump_stop_k = 5e3;
       }},
      {"smooth-sign-and-pow", false,
       [](io::GainsFile& g) {
         g.vehicle.damper.smooth_sign_velocity = 0.02;
         g.vehicle.damper.beta2 = 1.3;
       }},
      {"paper-vertex", false,
       [](io::GainsFile& g) {
         g.scheduling = io::Scheduling::kPaperVertex;
         g.rho_eps = 0.0;
       }},
  };
  for (const Variant& v : variants) {
    io::GainsFile gains = *l.gains;
    v.change(gains);
    CodegenOptions options;
    options.measured_rate = v.measured_rate;  // the kernel's measured-rate path is compiled only on request
    const GeneratedObserver generated = generateObserver(gains, options);
    // <math.h> (the kernel's tanh/pow branches) only for the design that needs it.
    const bool math = v.name == "smooth-sign-and-pow";
    EXPECT_EQ(generated.needs_math_library, math) << v.name;
    EXPECT_NE(generated.config.find(math ? "#define LPVFE_USE_MATH 1" : "#define LPVFE_USE_MATH 0"), std::string::npos) << v.name;
    // The spring's known force u (a third input) makes rows of polynomials only: that variant covers the
    // kernel's code for them, which generated code leaves out where no row has any.
    EXPECT_NE(generated.config.find(v.name == "nonlinear-spring" ? "#define LPVFE_SMOOTH_VARYING_ROWS 1" : "#define LPVFE_SMOOTH_VARYING_ROWS 0"),
              std::string::npos)
        << v.name;
    ASSERT_TRUE(buildDriver(generated, scratch, v.name));
    const Outputs library = runLibrary(gains, l.run, "", v.measured_rate);
    const Outputs twice = runDriver(scratch, v.name, sensorText(l.run, "", v.measured_rate), 2);
    ASSERT_EQ(twice.alpha_hat.size(), 2 * library.alpha_hat.size()) << v.name;
    const std::size_t n = library.alpha_hat.size();
    Outputs first, second;
    for (std::size_t k = 0; k < n; ++k) {
      for (auto [out, at] : {std::pair{&first, k}, std::pair{&second, n + k}}) {
        out->alpha_hat.push_back(twice.alpha_hat[at]);
        out->alarm.push_back(twice.alarm[at]);
        out->severity.push_back(twice.severity[at]);
        out->rho.push_back(twice.rho[at]);
        out->updating.push_back(twice.updating[at]);
        out->verdict.push_back(twice.verdict[at]);
      }
    }
    const Comparison c = compare(library, first);
    std::printf("[codegen] paper-appendix-a %s double: max |alpha_hat diff| %.3g, max |rho diff| %.3g N\n", v.name.c_str(),
                c.alpha, c.rho);
    EXPECT_EQ(c.alpha, 0.0) << v.name;
    EXPECT_EQ(c.rho, 0.0) << v.name;
    EXPECT_EQ(c.updating_mismatches, 0) << v.name;
    EXPECT_EQ(c.alarm_mismatches, 0) << v.name;
    EXPECT_EQ(c.verdict_mismatches, 0) << v.name;
    EXPECT_EQ(first.alpha_hat, second.alpha_hat) << v.name << ": reset must restart exactly";
    EXPECT_EQ(first.alarm, second.alarm) << v.name;
    EXPECT_EQ(first.verdict, second.verdict) << v.name;
  }
}

TEST(GeneratedObserver, CompilesAsStrictC99WithExtraWarnings) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  Scratch scratch;
  ASSERT_TRUE(haveTool("gcc", scratch));
  for (const Precision precision : {Precision::kDouble, Precision::kFloat}) {
    const auto dir = scratch.path() / (precision == Precision::kFloat ? "float" : "double");
    std::filesystem::create_directories(dir);
    writeObserver(generate(*l.gains, precision), dir.string());
    // The required flags, plus the ones that catch silent precision loss (-Wdouble-promotion: no double
    // arithmetic slips into the float version), at -O0 and -O2, and as C11.
    for (const std::string flags : {"-O0", "-O2 -Wconversion -Wshadow -Wdouble-promotion -Wstrict-prototypes -Wmissing-prototypes",
                                    "-O2 -std=c11 -Wcast-qual -Wundef"}) {
      for (const char* file : {kSourceName, kKernelSourceName}) {
        const ShellResult r = shell(std::string(kStrictC99) + " " + flags + " -c '" + (dir / file).string() + "' -o '" +
                                        (dir / "o.o").string() + "'",
                                    scratch);
        EXPECT_EQ(r.exit_code, 0) << file << " " << flags << "\n" << r.output;
      }
    }
  }
}

// arm-none-eabi-size of the object, and its undefined symbols: the float version calls nothing (no libm, no
// soft-float helper, no malloc); the double version only the AEABI soft-float helpers (double arithmetic and conversions).
TEST(GeneratedObserver, CompilesForCortexM4WithoutLibraryCalls) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  Scratch scratch;
  ASSERT_TRUE(haveTool("arm-none-eabi-gcc", scratch));
  ASSERT_TRUE(haveTool("arm-none-eabi-size", scratch));
  for (const Precision precision : {Precision::kDouble, Precision::kFloat}) {
    const std::string name = precision == Precision::kFloat ? "float" : "double";
    const auto dir = scratch.path() / name;
    std::filesystem::create_directories(dir);
    writeObserver(generate(*l.gains, precision), dir.string());
    // The plain flags, without -ffreestanding: the objects must not call memset/memcpy either.
    const std::string flags = "arm-none-eabi-gcc -std=c99 -Wall -Wextra -Werror -pedantic -mcpu=cortex-m4 -mthumb "
                              "-mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -fstack-usage -c ";
    long text = 0, data = 0, bss = 0, stack = 0;
    std::vector<std::filesystem::path> objects;
    for (const std::string file : {"lpvfe_observer", "lpvfe_kernel"}) {
      const auto object = dir / (file + ".o");
      const ShellResult build = shell(flags + "'" + (dir / (file + ".c")).string() + "' -o '" + object.string() + "'", scratch);
      ASSERT_EQ(build.exit_code, 0) << build.output;
      const ShellResult size = shell("arm-none-eabi-size '" + object.string() + "'", scratch);
      ASSERT_EQ(size.exit_code, 0) << size.output;
      std::smatch m;
      ASSERT_TRUE(std::regex_search(size.output, m, std::regex(R"(\n\s*(\d+)\s+(\d+)\s+(\d+)\s+(\d+))"))) << size.output;
      std::printf("[codegen] Cortex-M4 %s %s.o: text %s data %s bss %s\n", name.c_str(), file.c_str(), m[1].str().c_str(),
                  m[2].str().c_str(), m[3].str().c_str());
      text += std::stol(m[1]);
      data += std::stol(m[2]);
      bss += std::stol(m[3]);
      // The worst stack frame among the functions.
      std::ifstream su(dir / (file + ".su"));
      for (std::string line; std::getline(su, line);) {
        std::smatch f;
        if (std::regex_search(line, f, std::regex(R"(\t(\d+)\t)"))) stack = std::max(stack, std::stol(f[1]));
      }
      objects.push_back(object);
    }
    // The caller's state (RAM per damper): the size of one lpvfe_observer, as a zero-initialised object.
    std::ofstream(dir / "probe.c") << "#include \"lpvfe_observer.h\"\nlpvfe_observer lpvfe_probe;\n";
    const ShellResult probe = shell(flags + "-I'" + dir.string() + "' '" + (dir / "probe.c").string() + "' -o '" + (dir / "probe.o").string() +
                                        "' && arm-none-eabi-size '" + (dir / "probe.o").string() + "'",
                                    scratch);
    std::smatch p;
    ASSERT_TRUE(std::regex_search(probe.output, p, std::regex(R"(\n\s*(\d+)\s+(\d+)\s+(\d+)\s+(\d+))"))) << probe.output;
    std::printf("[codegen] Cortex-M4 %s: text %ld data %ld bss %ld bytes (flash %ld, static RAM %ld), max stack frame %ld, "
                "state (sizeof lpvfe_observer) %s bytes\n",
                name.c_str(), text, data, bss, text + data, data + bss, stack, p[3].str().c_str());
    ::testing::Test::RecordProperty("m4_" + name + "_text", std::to_string(text));
    ::testing::Test::RecordProperty("m4_" + name + "_data", std::to_string(data));
    ::testing::Test::RecordProperty("m4_" + name + "_bss", std::to_string(bss));
    EXPECT_GT(text, 1000);
    EXPECT_EQ(bss, 0) << "the caller owns every byte of state";
    EXPECT_LT(text + data, 64 * 1024) << "should fit a small microcontroller's flash";
    for (const auto& object : objects) {
      const ShellResult undefined = shell("arm-none-eabi-nm -u '" + object.string() + "'", scratch);
      ASSERT_EQ(undefined.exit_code, 0) << undefined.output;
      std::istringstream symbols(undefined.output);
      for (std::string kind, symbol; symbols >> kind >> symbol;) {
        if (symbol.rfind("lpvfe_", 0) == 0) continue;  // the data's calls into the kernel
        if (precision == Precision::kFloat) {
          ADD_FAILURE() << object.filename() << " (float) calls " << symbol;
        } else {
          EXPECT_EQ(symbol.rfind("__aeabi_", 0), 0u) << object.filename() << " (double) calls " << symbol;  // soft double helpers
        }
      }
    }
  }
}

TEST(GeneratedObserver, CarriesProvenanceUnitsAndTheFlopCount) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  const GeneratedObserver g = generate(*l.gains, Precision::kFloat);
  for (const std::string& text : {g.header, g.source}) {
    EXPECT_NE(text.find("vehicle:   soben-car"), std::string::npos);
    EXPECT_NE(text.find("banded schedule"), std::string::npos);
    EXPECT_NE(text.find("written by lpvfe " + l.gains->software_version), std::string::npos);
    EXPECT_NE(text.find(l.gains->source), std::string::npos);
    EXPECT_NE(text.find(std::to_string(g.flops.total()) + " floating-point operations"), std::string::npos);
  }
  EXPECT_NE(g.header.find("#define LPVFE_OBSERVER_FLOPS_PER_STEP " + std::to_string(g.flops.total())), std::string::npos);
  EXPECT_NE(g.header.find("m/s^2"), std::string::npos);
  // --float: every real is a float and every floating literal carries the f suffix; no malloc anywhere.
  EXPECT_NE(g.config.find("#define LPVFE_FLOAT 1"), std::string::npos);
  for (const std::string& text : {g.header, g.source}) {
    std::string code = std::regex_replace(text, std::regex(R"(/\*[\s\S]*?\*/)"), " ");  // comments out
    EXPECT_EQ(code.find("double"), std::string::npos);
    EXPECT_EQ(code.find("malloc"), std::string::npos);
    std::smatch m;
    const std::regex literal(R"((^|[^\w.])(\d+\.\d*(e[-+]?\d+)?|\d+e[-+]?\d+)(f?))");
    for (auto it = std::sregex_iterator(code.begin(), code.end(), literal); it != std::sregex_iterator(); ++it) {
      EXPECT_EQ((*it)[4].str(), "f") << "literal without f suffix: " << (*it)[2].str();
    }
  }
  // 7 states: the observer update dominates (5 n^2 + 29 n + ...).
  std::printf("[codegen] flops per step %d (%zu blocks), tables %zu bytes (float)\n", g.flops.total(), g.flops.blocks.size(),
              g.table_bytes);
  EXPECT_GT(g.flops.total(), 5 * 49);
  EXPECT_LT(g.flops.total(), 1000);
}

TEST(GeneratedObserver, RefusesGainsItCannotGenerateNamingTheFileAndField) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  auto expectRefusal = [](io::GainsFile g, Precision precision, const std::string& what) {
    g.source = "bad-gains.toml";
    try {
      (void)generate(g, precision);
      ADD_FAILURE() << "accepted " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad-gains.toml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  io::GainsFile g = *l.gains;
  g.phi.pop_back();  // a table that does not match its grid
  expectRefusal(g, Precision::kDouble, "inconsistent gains table");
  g = *l.gains;
  g.gamma[3](2, 1) = std::nan("");
  expectRefusal(g, Precision::kDouble, "discrete.gamma entry 4");
  g = *l.gains;
  g.phi[0](0, 6) = 1e39;  // fine as a double, infinite as a float
  expectRefusal(g, Precision::kFloat, "discrete.phi entry 1");
  g = *l.gains;
  g.vehicle.spring.k_s3 = -5.0;
  expectRefusal(g, Precision::kDouble, "k_s3");
  g = *l.gains;
  g.vehicle.damper.tau = 0.0;
  expectRefusal(g, Precision::kDouble, "tau");
  // A file written for another model: the reader refuses it before the generator sees it.
  Scratch scratch;
  const auto path = scratch.path() / "other-model.toml";
  io::writeGainsFile(*l.gains, path.string());
  std::string text = readWhole(path);
  text = std::regex_replace(text, std::regex("states = 7"), "states = 5");
  std::ofstream(path) << text;
  try {
    (void)io::readGainsFile(path.string());
    ADD_FAILURE() << "read a 5-state gains file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other-model.toml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("states"), std::string::npos) << e.what();
  }
}

TEST(GeneratedObserver, WritesBothFilesOrNeither) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  const GeneratedObserver g = generate(*l.gains, Precision::kDouble);
  Scratch scratch;
  EXPECT_THROW(writeObserver(g, (scratch.path() / "missing").string()), InputError);
  EXPECT_TRUE(std::filesystem::is_empty(scratch.path()));
  writeObserver(g, scratch.path().string());
  for (const auto& [name, text] : g.files()) EXPECT_EQ(readWhole(scratch.path() / name), *text) << name;
}

// The kernel the generator ships is the file the library compiled, byte for byte, in both precisions: the
// library and the generated code cannot drift apart.
TEST(GeneratedObserver, ShipsTheLibrarysKernelByteForByte) {
  const Logged& l = logged("paper-appendix-a", kDuration);
  const std::string header = readWhole(std::filesystem::path(LPVFE_SOURCE_DIR) / "src/kernel" / kKernelHeaderName);
  const std::string source = readWhole(std::filesystem::path(LPVFE_SOURCE_DIR) / "src/kernel" / kKernelSourceName);
  ASSERT_GT(source.size(), 1000u);
  for (const Precision precision : {Precision::kDouble, Precision::kFloat}) {
    const GeneratedObserver g = generate(*l.gains, precision);
    EXPECT_TRUE(g.kernel_header == header) << "lpvfe_kernel.h differs from src/kernel's (rebuild: CMake embeds it)";
    EXPECT_TRUE(g.kernel_source == source) << "lpvfe_kernel.c differs from src/kernel's (rebuild: CMake embeds it)";
    // The data file holds no estimator code of its own: only tables, the design constant and the three API calls.
    EXPECT_EQ(g.source.find("for ("), std::string::npos);
    EXPECT_EQ(g.source.find("if ("), std::string::npos);
  }
}

}  // namespace
}  // namespace lpvfe::codegen::testing
