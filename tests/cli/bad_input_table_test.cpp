// Issue 17's cases as a table: input, expected exit code, expected message fragment, expected files. No
// case may exit 0 with a wrong or truncated output: edited or implausible gains files, wild log samples,
// an output that is an input, a full disk (the write seam of io/atomic_file.h, and a real 64 KiB tmpfs
// where the machine lets a user namespace mount one), and a user's log gone wrong as logs do (time stamps,
// another rate, a duty in percent, an acceleration in g, a deflection in mm, one sensor reversed, cells and
// rows cut or garbled).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <fstream>
#include <functional>
#include <regex>

#include "cli_test_support.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::testing {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = sineStepScenarioToml({.duration = 3.0, .duty = 0.25, .t_start = 1.5, .alpha_end = 0.8, .metrics_from = 0.5, .estimators = {"lpv"}});

struct Fixture {
  TemporaryDirectory scratch;
  fs::path gains, scenario, run;
  std::string gains_text;
};

const Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    x.gains = x.scratch.path() / "gains.toml";
    x.run = x.scratch.path() / "run.csv";
    x.scenario = x.scratch.write("s.toml", kScenario);
    const CommandResult design = runCli("design -o '" + x.gains.string() + "'", x.scratch);
    EXPECT_EQ(design.exit_code, 0) << design.err;
    const CommandResult sim = runCli("simulate '" + x.scenario.string() + "' --gains '" + x.gains.string() + "' -o '" + x.run.string() + "'", x.scratch);
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    x.gains_text = readWhole(x.gains);
    return x;
  }();
  return f;
}

// The gains file's text with the first match of `pattern` replaced.
std::string editedGains(const std::string& pattern, const std::string& replacement) {
  const std::string& text = fixture().gains_text;
  const std::string edited = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  EXPECT_NE(edited, text) << "pattern not found: " << pattern;
  return edited;
}

// The gains file's text with every entry of every discrete.phi matrix multiplied by `factor`.
std::string scaledPhi(double factor) {
  std::string text = fixture().gains_text;
  const auto start = text.find("\nphi = [");
  const auto end = text.find("\n]", start);
  std::string block = text.substr(start, end - start);
  std::string scaled;
  std::regex number("(-?[0-9][0-9.e+-]*)");
  std::sregex_iterator it(block.begin(), block.end(), number), last;
  std::size_t at = 0;
  for (; it != last; ++it) {
    scaled += block.substr(at, static_cast<std::size_t>(it->position()) - at);
    scaled += std::to_string(std::stod(it->str()) * factor);
    at = static_cast<std::size_t>(it->position() + it->length());
  }
  scaled += block.substr(at);
  return text.replace(start, end - start, scaled);
}

struct Case {
  std::string name;
  std::string gains_text;   // written as the case's gains file ("" : the fixture's)
  std::string arguments;    // after "estimate --gains G --data LOG -o OUT"; {dir} is the case's directory
  std::function<void(io::TimeSeries&)> edit_log;  // applied to a copy of the run ({} : the run as it is)
  int exit_code;
  std::string fragment;     // in stderr
  bool output_written;      // OUT exists afterwards
  std::string environment = "";
  std::function<void(std::string&)> edit_text = {};  // applied to the log's CSV text after edit_log
};

void setColumn(io::TimeSeries& log, const std::string& name, std::size_t row, double value) {
  for (std::size_t i = 0; i < log.names.size(); ++i) {
    if (log.names[i] == name) log.columns[i][row] = value;
  }
}

void scaleColumn(io::TimeSeries& log, const std::string& name, double factor) {
  for (std::size_t i = 0; i < log.names.size(); ++i) {
    if (log.names[i] != name) continue;
    for (double& v : log.columns[i]) v *= factor;
  }
}

// Every other row: a log at half the gains file's rate.
void everyOtherRow(io::TimeSeries& log) {
  for (auto& column : log.columns) {
    std::vector<double> kept;
    for (std::size_t i = 0; i < column.size(); i += 2) kept.push_back(column[i]);
    column = kept;
  }
}

// The CSV text's line `line` (0: the header) cut after its `cells` first cells.
void cutLine(std::string& text, std::size_t line, std::size_t cells) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < line; ++i) start = text.find('\n', start) + 1;
  std::size_t end = start;
  for (std::size_t i = 0; i < cells; ++i) end = text.find(',', end) + 1;
  text.erase(end - 1, text.find('\n', start) - (end - 1));
}

void replaceFirst(std::string& text, const std::string& what, const std::string& with) {
  text.replace(text.find(what), what.size(), with);
}

std::vector<Case> cases() {
  return {
      {"clean run", "", "", {}, 0, "wrote", true},
      {"edited gains", editedGains("decay_rate = [0-9.e+-]+", "decay_rate = 11"), "", {}, 2, "key 'digest'", false},
      {"edited gains allowed", editedGains("decay_rate = [0-9.e+-]+", "decay_rate = 11"), "--allow-edited-gains", {}, 0,
       "warning: ", true},
      {"old gains without a digest", editedGains("\ndigest = \"[^\"]*\"", ""), "", {}, 0, "no 'digest' key", true},
      {"an entry of 1e308", editedGains("(\ngamma = \\[\n  \\[)[^,]*", "$011e308"), "--allow-edited-gains", {}, 2,
       "key 'discrete.gamma' entry 1, row 1, column 1 is 1e+308", false},
      {"transition matrix x 100", scaledPhi(100.0), "--allow-edited-gains", {}, 2, "is not a stable observer", false},
      {"vertex_rho = [0, 0]", editedGains("vertex_rho = \\[[^\\]]*\\]", "vertex_rho = [0, 0]"), "--allow-edited-gains", {}, 2,
       "key 'gains.vertex_rho'", false},
      {"tau = 1e-300", editedGains("tau = [0-9.e+-]+", "tau = 1e-300"), "--allow-edited-gains", {}, 2, "key 'damper.tau'", false},
      {"vehicle edited without the matrices", editedGains("m_s = [0-9.e+-]+", "m_s = 300"), "--allow-edited-gains", {}, 2,
       "the model rebuilt from", false},
      {"repeated grid value", editedGains("rho_grid = \\[-21, [-0-9.e+]+,", "rho_grid = [-21, -21,"), "--allow-edited-gains", {},
       2, "key 'discrete.rho_grid' entry 2 (-21 N) must be above entry 1", false},
      {"zs_ddot = 1e308 in one row", "", "", [](io::TimeSeries& l) { setColumn(l, "zs_ddot", 1500, 1e308); }, 0,
       "beyond the plausibility limit", true},
      {"zs_ddot = inf in one row", "", "", [](io::TimeSeries& l) { setColumn(l, "zs_ddot", 1500, INFINITY); }, 0,
       "1 not a number", true},
      {"truth alpha = 7", "", "", [](io::TimeSeries& l) { setColumn(l, "alpha", 100, 7.0); }, 2, "column 'alpha', row 102", false},
      {"output is the log", "", "-o {log}", {}, 2, "(--data), which the run would replace", false},
      {"disk full writing CSV", "", "", {}, 1, "No space left on device", false, "LPVFE_FAIL_WRITES_AFTER_BYTES=5000"},
      {"disk full writing MAT", "", "-o {dir}/out.mat", {}, 1, "No space left on device", false, "LPVFE_FAIL_WRITES_AFTER_BYTES=5000"},
      // A user's log gone wrong in the ways logs do (each used to be tried by hand; none may read as a result).
      {"a repeated time stamp", "", "", [](io::TimeSeries& l) { setColumn(l, "t", 500, l.column("t")[499]); }, 2,
       "column 't', row 502: time is not increasing", false},
      {"time going backwards", "", "", [](io::TimeSeries& l) { setColumn(l, "t", 500, 0.1); }, 2, "time is not increasing", false},
      {"a log at half the rate", "", "", everyOtherRow, 2, "differs from the estimator's sample time", false},
      {"time not a number", "", "", [](io::TimeSeries& l) { setColumn(l, "t", 700, NAN); }, 2, "time is not a finite number", false},
      {"duty cycle in percent", "", "", [](io::TimeSeries& l) { scaleColumn(l, "d_c", 100.0); }, 2,
       "it is a fraction, not a percentage", false},
      {"duty cycle negative", "", "", [](io::TimeSeries& l) { scaleColumn(l, "d_c", -1.0); }, 2, "is outside [0, 1]", false},
      {"acceleration in g", "", "", [](io::TimeSeries& l) { scaleColumn(l, "zs_ddot", 1.0 / 9.80665); }, 2,
       "'zs_ddot' looks like it is in g", false},
      {"deflection in mm", "", "", [](io::TimeSeries& l) { scaleColumn(l, "z_def", 1000.0); }, 2, "millimetres", false},
      {"acceleration sensor reversed", "", "", [](io::TimeSeries& l) { scaleColumn(l, "zs_ddot", -1.0); }, 2,
       "have opposite signs", false},
      {"deflection sensor reversed", "", "", [](io::TimeSeries& l) { scaleColumn(l, "z_def", -1.0); }, 2,
       "have opposite signs", false},
      {"both sensors reversed (the car upside down)", "", "",
       [](io::TimeSeries& l) { scaleColumn(l, "z_def", -1.0), scaleColumn(l, "zs_ddot", -1.0); }, 0, "wrote", true},
      {"a reversed sensor mended with --scale", "", "--scale zs_ddot=-1", [](io::TimeSeries& l) { scaleColumn(l, "zs_ddot", -1.0); },
       0, "wrote", true},
      {"acceleration logged 3 ms late", "", "",
       [](io::TimeSeries& l) {
         for (std::size_t c = 0; c < l.names.size(); ++c) {
           if (l.names[c] != "zs_ddot") continue;
           const std::vector<double> original = l.columns[c];
           for (std::size_t k = 3; k < original.size(); ++k) l.columns[c][k] = original[k - 3];
         }
       },
       0, "column 'zs_ddot' is late against 'z_def' by about 3", true},
      {"acceleration logged 3 ms late, realigned with --shift", "", "--shift zs_ddot=-0.003",
       [](io::TimeSeries& l) {
         for (std::size_t c = 0; c < l.names.size(); ++c) {
           if (l.names[c] != "zs_ddot") continue;
           const std::vector<double> original = l.columns[c];
           for (std::size_t k = 3; k < original.size(); ++k) l.columns[c][k] = original[k - 3];
         }
       },
       0, "wrote", true},
      {"--shift of the time column", "", "--shift t=0.001", {}, 2, "--shift t: the time column is the reference", false},
      {"--shift that is not a time in s", "", "--shift zs_ddot=3ms", {}, 2, "must read COLUMN=SECONDS", false},
      {"--shift of a column the log lacks", "", "--shift acc=0.001", {}, 2, "--shift acc=0.001: no column 'acc'", false},
      {"no zs_ddot column", "", "", {}, 2, "no column 'zs_ddot'", false, "",
       [](std::string& text) { replaceFirst(text, ",zs_ddot,", ",acc,"); }},
      {"a column named twice", "", "", {}, 2, "column name 'z_def' appears twice", false, "",
       [](std::string& text) { replaceFirst(text, ",zs_ddot,", ",z_def,"); }},
      {"a short row", "", "", {}, 2, "row 702 has 3 cells", false, "", [](std::string& text) { cutLine(text, 701, 3); }},
      {"a cell that is text", "", "", {}, 2, "'abc' is not a number", false, "",
       [](std::string& text) {
         std::size_t start = 0;
         for (int i = 0; i < 701; ++i) start = text.find('\n', start) + 1;
         const std::size_t cell = text.find(',', start) + 1;
         text.replace(cell, text.find(',', cell) - cell, "abc");
       }},
      {"the header only", "", "", {}, 2, "the log has 0 rows", false, "",
       [](std::string& text) { text.erase(text.find('\n') + 1); }},
  };
}

TEST(BadInputTable, EveryCaseExitsAsExpectedAndLeavesOnlyTheExpectedFiles) {
  const Fixture& f = fixture();
  const io::TimeSeries run = io::readTimeSeries(f.run.string());
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    TemporaryDirectory dir;
    const fs::path gains = c.gains_text.empty() ? f.gains : dir.write("gains.toml", c.gains_text);
    fs::path log = f.run;
    if (c.edit_log || c.edit_text) {
      io::TimeSeries copy = run;
      if (c.edit_log) c.edit_log(copy);
      log = dir.path() / "log.csv";
      io::writeTimeSeriesCsv(copy, log.string());
      if (c.edit_text) {
        std::string text = readWhole(log);
        c.edit_text(text);
        std::ofstream(log, std::ios::binary | std::ios::trunc) << text;
      }
    } else if (c.arguments.find("{log}") != std::string::npos) {
      log = dir.path() / "log.csv";
      fs::copy_file(f.run, log);
    }
    std::string arguments = c.arguments;
    arguments = std::regex_replace(arguments, std::regex("\\{dir\\}"), dir.path().string());
    arguments = std::regex_replace(arguments, std::regex("\\{log\\}"), log.string());
    const fs::path out = arguments.find("-o ") != std::string::npos ? fs::path(arguments.substr(arguments.find("-o ") + 3))
                                                                  : dir.path() / "out.csv";
    const std::string output_option = arguments.find("-o ") != std::string::npos ? "" : " -o '" + out.string() + "'";
    const auto before = fs::exists(log) ? fs::last_write_time(log) : fs::file_time_type{};
    const CommandResult r = runCli("estimate --gains '" + gains.string() + "' --data '" + log.string() + "'" + output_option + " --json " +
                                       arguments,
                                   dir, c.environment);
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
    if (c.exit_code == 2) {
      EXPECT_TRUE(r.err.find(gains.string()) != std::string::npos || r.err.find(log.string()) != std::string::npos)
          << "the message names neither the gains file nor the log: " << r.err;
    }
    // With --json, stdout holds exactly one object: the summary, or the error with its file and key.
    const nlohmann::json reply = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(reply.is_discarded()) << "stdout is not one JSON object: " << r.out;
    if (c.exit_code == 0) {
      EXPECT_TRUE(reply.contains("estimators")) << r.out;
    } else {
      ASSERT_TRUE(reply.contains("error")) << r.out;
      EXPECT_NE(reply["error"]["message"].get<std::string>().find(c.fragment), std::string::npos) << r.out;
      EXPECT_TRUE(reply["error"].contains("file") && reply["error"].contains("key")) << r.out;
      if (c.gains_text.size() > 0) {
        EXPECT_EQ(reply["error"]["file"], gains.string()) << r.out;
        EXPECT_TRUE(reply["error"]["key"].is_string()) << r.out;
      }
    }
    if (out != log) {
      EXPECT_EQ(fs::exists(out), c.output_written) << out;
    }
    if (fs::exists(log)) {
      EXPECT_EQ(fs::last_write_time(log), before);  // the input is never replaced
    }
    // Nothing else: no temporary left behind.
    for (const auto& entry : fs::directory_iterator(dir.path())) {
      const std::string leaf = entry.path().filename().string();
      EXPECT_TRUE(leaf == "stdout.txt" || leaf == "stderr.txt" || leaf == "gains.toml" || leaf == "log.csv" ||
                  entry.path() == out)
          << "unexpected file " << leaf;
    }
  }
}

// One wild sample no longer ruins the run: alpha_hat stays within 0.02 of the clean run's, all the way.
TEST(BadInputTable, OneWildAccelerationOrRateSampleDoesNotRuinAlphaHat) {
  const Fixture& f = fixture();
  TemporaryDirectory dir;
  io::TimeSeries run = io::readTimeSeries(f.run.string());
  // A measured rate column (the simulated run has none): the central difference of z_def.
  const auto& z = run.column("z_def");
  std::vector<double> rate(z.size(), 0.0);
  for (std::size_t k = 1; k + 1 < z.size(); ++k) rate[k] = (z[k + 1] - z[k - 1]) / 0.002;
  rate[0] = rate[1];
  rate.back() = rate[rate.size() - 2];
  run.add("z_def_dot", rate);
  const auto estimate = [&](const std::string& column, double value) {
    io::TimeSeries copy = run;
    if (!column.empty()) setColumn(copy, column, 1200, value);
    const fs::path log = dir.path() / "log.csv", out = dir.path() / "out.csv";
    io::writeTimeSeriesCsv(copy, log.string());
    const CommandResult r = runCli("estimate --gains '" + f.gains.string() + "' --data '" + log.string() + "' -o '" +
                                       out.string() + "' --json", dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return std::make_pair(io::readTimeSeries(out.string()).column("alpha_hat_lpv"), nlohmann::json::parse(r.out));
  };
  const auto [clean, clean_summary] = estimate("", 0.0);
  for (const char* column : {"zs_ddot", "z_def_dot"}) {
    SCOPED_TRACE(column);
    const auto [wild, summary] = estimate(column, 1e308);
    ASSERT_EQ(wild.size(), clean.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < wild.size(); ++k) worst = std::max(worst, std::abs(wild[k] - clean[k]));
    std::printf("[wild sample] %s = 1e308 at row 1202: max |alpha_hat - clean| = %.3g\n", column, worst);
    EXPECT_LT(worst, 0.02);
    EXPECT_EQ(summary["held_samples"][column]["outside_limit"], 1);
    EXPECT_EQ(summary["held_samples"][column]["first_row"], 1202);
    EXPECT_GT(summary["plausibility_limits"][column].get<double>(), 1.0);
    // Not frozen: the fault (alpha 1 -> 0.8 at 1.5 s) is still tracked after the wild sample.
    EXPECT_LT(wild.back(), 0.9);
    EXPECT_NE(summary["warnings"].dump().find(column), std::string::npos);
  }
}

// The write checks of simulate, CSV and MAT, under the seam and on a real small tmpfs.
TEST(BadInputTable, SimulateOnAFullDiskExitsNonZeroAndLeavesNothing) {
  const Fixture& f = fixture();
  for (const char* name : {"run.csv", "run.mat"}) {
    TemporaryDirectory dir;
    const fs::path out = dir.path() / name;
    const CommandResult r = runCli("simulate '" + f.scenario.string() + "' --gains '" + f.gains.string() + "' -o '" + out.string() + "'",
                                   dir, "LPVFE_FAIL_WRITES_AFTER_BYTES=100000");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("cannot write '" + out.string() + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  // A real full disk: a 64 KiB tmpfs in a private mount namespace (skipped where none can be made).
  // estimate writes there (simulate refuses such a run before it starts, as it should: see below).
  TemporaryDirectory dir;
  {
    // The probe mounts too: a machine may allow user namespaces but not a tmpfs mount in them.
    const fs::path probe = dir.path() / "probe";
    fs::create_directories(probe);
    const std::string command = "unshare -rm sh -c \"mount -t tmpfs -o size=64k tmpfs '" + probe.string() + "'\" > /dev/null 2>&1";
    if (std::system(command.c_str()) != 0) GTEST_SKIP() << "no tmpfs in a user namespace here";
  }
  const auto onSmallDisk = [&](const std::string& command_after_mount, const std::string& listed) {
    const fs::path mount = dir.path() / "small";
    fs::create_directories(mount);
    const std::string inner = "mount -t tmpfs -o size=64k tmpfs '" + mount.string() + "' && " + LPVFE_CLI + " " +
                              command_after_mount + "; echo exit=\\$?; ls -A '" + mount.string() + "'";
    const CommandResult r = runShellCommand("unshare -rm sh -c \"" + inner + "\"", dir);
    EXPECT_EQ(r.out.find(listed), std::string::npos) << listed << " was left on the full disk: " << r.out;
    return r;
  };
  const std::string small = (dir.path() / "small").string();
  for (const char* name : {"out.csv", "out.mat"}) {
    const CommandResult r = onSmallDisk("estimate --gains '" + f.gains.string() + "' --data '" + f.run.string() + "' -o '" +
                                            small + "/" + name + "'", name);
    EXPECT_NE(r.out.find("exit=1"), std::string::npos) << name << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << name << ": " << r.err;
  }
  const CommandResult refused = onSmallDisk("simulate '" + f.scenario.string() + "' --gains '" + f.gains.string() + "' -o '" +
                                                small + "/run.mat'", "run.mat");
  EXPECT_NE(refused.out.find("exit=2"), std::string::npos) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("free"), std::string::npos) << refused.err;
}

// A run that cannot fit in memory is refused before it starts, with the figure (1e6 s grew without bound,
// 1e308 s failed with "vector::reserve").
TEST(BadInputTable, SimulateRefusesARunThatDoesNotFitInMemory) {
  for (const char* duration : {"1e6", "1e308"}) {
    TemporaryDirectory dir;
    const fs::path scenario = dir.write("long.toml", std::regex_replace(kScenario, std::regex("duration = 3.0"),
                                                                        std::string("duration = ") + duration));
    const CommandResult r = runCli("simulate '" + scenario.string() + "' -o '" + (dir.path() / "run.csv").string() + "'", dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("GiB in memory"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(scenario.string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.path() / "run.csv"));
  }
}

// The content checks refuse no real design: the paper's vertex design (alpha unobservable at rho = 0, a
// unit eigenvalue there by construction) and a first-order road model load and run, every estimator with
// them (the baselines take the design's road model, estimation/baseline_road.h; a first-order design was
// refused for them, exit 2, before 2026-12-24).
TEST(BadInputTable, RealDesignsOfEveryKindPassTheContentChecks) {
  const Fixture& f = fixture();
  TemporaryDirectory dir;
  const fs::path first_order = dir.write("first-order.toml", "[road_model]\nkind = \"first-order\"\ncorner = 2.0\n");
  for (const std::string& config : {std::string(LPVFE_SOURCE_DIR) + "/designs/paper-vertex.toml", first_order.string()}) {
    const fs::path gains = dir.path() / "g.toml";
    const CommandResult design = runCli("design --config '" + config + "' -o '" + gains.string() + "'", dir);
    ASSERT_EQ(design.exit_code, 0) << design.err;
    const fs::path output = dir.path() / "o.csv";
    const CommandResult run = runCli("estimate --gains '" + gains.string() + "' --data '" + f.run.string() + "' -o '" +
                                         output.string() + "' --estimators lpv,smo,ekf,lti", dir);
    EXPECT_EQ(run.exit_code, 0) << config << ": " << run.err;
    EXPECT_EQ(run.err.find("warning: " + gains.string()), std::string::npos) << run.err;  // no load warning
    const std::string text = readWhole(output);
    const std::string header = text.substr(0, text.find('\n'));
    for (const char* name : {"lpv", "smo", "ekf", "lti"}) {
      EXPECT_NE(header.find(std::string("alpha_hat_") + name), std::string::npos) << config << ": " << header;
    }
  }
}

// codegen leaves no empty directory behind when its files cannot be written, and a directory under a
// regular file is bad input (it was "filesystem error", exit 1).
TEST(BadInputTable, CodegenLeavesNoDirectoryOnFailure) {
  const Fixture& f = fixture();
  TemporaryDirectory dir;
  const fs::path out = dir.path() / "new" / "deeper";
  const CommandResult full = runCli("codegen --gains '" + f.gains.string() + "' -o '" + out.string() + "'", dir,
                                    "LPVFE_FAIL_WRITES_AFTER_BYTES=100");
  EXPECT_EQ(full.exit_code, 1) << full.err;
  EXPECT_NE(full.err.find("No space left on device"), std::string::npos) << full.err;
  EXPECT_FALSE(fs::exists(dir.path() / "new"));
  const fs::path file = dir.write("plain", "x");
  const CommandResult under_file = runCli("codegen --gains '" + f.gains.string() + "' -o '" + (file / "sub").string() + "'", dir);
  EXPECT_EQ(under_file.exit_code, 2) << under_file.err;
  EXPECT_NE(under_file.err.find("cannot create the directory"), std::string::npos) << under_file.err;
}

// identify with a fit series that cannot be written writes no damper file (it wrote d.toml, then exited 2).
TEST(BadInputTable, IdentifyWritesBothOutputsOrNeither) {
  const fs::path source(LPVFE_SOURCE_DIR);
  TemporaryDirectory dir;
  std::string scenario = readWhole(source / "scenarios/bench-identification.toml");
  scenario = std::regex_replace(scenario, std::regex("\nduration = [^\n]*"), "\nduration = 3.0");
  scenario = std::regex_replace(scenario, std::regex("\nvehicle = [^\n]*"), "\nvehicle = \"" + (source / "vehicles/soben-car.toml").string() + "\"");
  const fs::path bench = dir.write("bench.toml", scenario), log = dir.path() / "bench.csv";
  ASSERT_EQ(runCli("simulate '" + bench.string() + "' -o '" + log.string() + "'", dir).exit_code, 0);
  const fs::path plain = dir.write("afile", "x"), damper = dir.path() / "d.toml";
  const CommandResult bad_fit = runCli("identify --data '" + log.string() + "' -o '" + damper.string() + "' --fit-csv '" +
                                           (plain / "fit.csv").string() + "'", dir);
  EXPECT_EQ(bad_fit.exit_code, 2) << bad_fit.err;
  EXPECT_NE(bad_fit.err.find("afile"), std::string::npos) << bad_fit.err;
  EXPECT_FALSE(fs::exists(damper));
  // The damper file failing after the fit series is complete (its target is a directory): the fit series is
  // not renamed into place either, so an old one stays as it was and no temporary is left.
  const fs::path old_fit = dir.write("fit.csv", "old"), as_directory = dir.path() / "adir";
  fs::create_directory(as_directory);
  const CommandResult bad_damper = runCli("identify --data '" + log.string() + "' -o '" + as_directory.string() +
                                              "' --fit-csv '" + old_fit.string() + "'", dir);
  EXPECT_EQ(bad_damper.exit_code, 2) << bad_damper.err;
  EXPECT_EQ(readWhole(old_fit), "old");
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
  const CommandResult onto_log = runCli("identify --data '" + log.string() + "' -o '" + log.string() + "'", dir);
  EXPECT_EQ(onto_log.exit_code, 2) << onto_log.err;
  EXPECT_NE(onto_log.err.find("(--data)"), std::string::npos) << onto_log.err;
}

TEST(BadInputTable, SimulateRefusesToOverwriteItsScenario) {
  const Fixture& f = fixture();
  TemporaryDirectory dir;
  const fs::path scenario = dir.write("s.csv", readWhole(f.scenario));
  const CommandResult r = runCli("simulate '" + scenario.string() + "' -o '" + scenario.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the scenario"), std::string::npos) << r.err;
  EXPECT_EQ(readWhole(scenario), readWhole(f.scenario));
}

}  // namespace
}  // namespace lpvfe::testing
