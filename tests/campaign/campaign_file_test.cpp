// Campaign files (campaign/campaign_file.h): a grid has every combination once, the random factors follow
// their distributions (Kolmogorov-Smirnov with a fixed seed), the draws depend only on (seed, case), and a
// bad file is refused naming the file and the key, before any case runs (exit 2 from the CLI).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "lpvfe/campaign/campaign_file.h"
#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::campaign {
namespace {

namespace fs = std::filesystem;

// A campaign file in a fresh temporary directory, its base scenario the stress step drive.
std::string writeCampaign(const std::string& name, const std::string& body) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  const fs::path dir = fs::temp_directory_path() / ("lpvfe-campaign-file-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << "scenarios = [\"" << LPVFE_SOURCE_DIR << "/scenarios/stress/step.toml\"]\n" << body;
  return path.string();
}

// A data file beside the campaign files.
std::string writeFile(const std::string& name, const std::string& body) {
  const fs::path path = fs::path(writeCampaign("unused.toml", "")).parent_path() / name;
  std::ofstream(path) << body;
  return path.string();
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

const FactorValue& factor(const CampaignCase& k, const std::string& name) {
  for (const auto& [n, v] : k.factors) {
    if (n == name) return v;
  }
  throw std::out_of_range("no factor " + name);
}

std::string loadError(const std::string& path) {
  try {
    loadCampaign(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CampaignFile, GridHasEveryCombinationOnce) {
  const std::string path = writeCampaign("grid.toml",
                                         "[grid]\nfault.size = [0.0, 0.2]\nroad.frequency = [2.0, 4.0, 6.0]\n"
                                         "damper.model = [\"er\", \"bouc-wen\"]\n");
  const Campaign c = loadCampaign(path);
  ASSERT_EQ(c.cases.size(), 12u);
  std::set<std::string> seen;
  for (const CampaignCase& k : c.cases) {
    std::string key;
    for (const auto& [name, value] : k.factors) key += name + "=" + value.toString() + ";";
    EXPECT_TRUE(seen.insert(key).second) << "twice: " << key;
    // The factors are applied to the drive, not only listed.
    const sim::Scenario& s = k.spec.drive;
    EXPECT_EQ(s.road.frequency, factor(k, "road.frequency").number);
    EXPECT_EQ(s.fault.kind == vehicle::FaultSpec::Kind::kNone, factor(k, "fault.size").number == 0.0);
    EXPECT_EQ(s.fault.alpha_end, 1.0 - factor(k, "fault.size").number);
    EXPECT_EQ(s.plant_damper.model == sim::PlantDamperSpec::Model::kBoucWen, factor(k, "damper.model").text == "bouc-wen");
  }
  for (const double size : {0.0, 0.2}) {
    for (const double f : {2.0, 4.0, 6.0}) {
      for (const char* m : {"er", "bouc-wen"}) {
        // In the order of application (campaign_file.h), whatever the file's order.
        const std::string key = std::string("damper.model=") + m + ";road.frequency=" + FactorValue{false, f, {}}.toString() +
                                ";fault.size=" + FactorValue{false, size, {}}.toString() + ";";
        EXPECT_TRUE(seen.count(key)) << "missing " << key;
      }
    }
  }
}

// The largest distance between the empirical CDF of `values` and `cdf`.
template <typename Cdf>
double ksDistance(std::vector<double> values, Cdf cdf) {
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  double d = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double f = cdf(values[i]);
    d = std::max({d, std::abs(f - static_cast<double>(i) / n), std::abs(static_cast<double>(i + 1) / n - f)});
  }
  return d;
}

TEST(CampaignFile, RandomFactorsFollowTheirDistributions) {
  const std::string path = writeCampaign("random.toml",
                                         "seed = 12345\nsamples = 2000\n[random]\n"
                                         "damper.c_nom_scale = { distribution = \"normal\", mean = 1.0, sd = 0.1 }\n"
                                         "damper.tau_scale = { distribution = \"lognormal\", median = 1.2, sigma = 0.3 }\n"
                                         "road.speed = { distribution = \"uniform\", min = 8.0, max = 20.0 }\n");
  const Campaign c = loadCampaign(path);
  ASSERT_EQ(c.cases.size(), 2000u);
  std::vector<double> normal, lognormal, uniform;
  for (const CampaignCase& k : c.cases) {
    normal.push_back(k.spec.drive.plant_damper.c_nom_scale);
    lognormal.push_back(k.spec.drive.plant_damper.tau_scale);
    uniform.push_back(k.spec.drive.road.speed);
  }
  // Kolmogorov-Smirnov at the 0.1 % level: D < 1.95 / sqrt(n) (0.0436 for n = 2000).
  const double critical = 1.95 / std::sqrt(2000.0);
  const auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  EXPECT_LT(ksDistance(normal, [&](double x) { return phi((x - 1.0) / 0.1); }), critical);
  EXPECT_LT(ksDistance(lognormal, [&](double x) { return phi(std::log(x / 1.2) / 0.3); }), critical);
  EXPECT_LT(ksDistance(uniform, [](double x) { return std::clamp((x - 8.0) / 12.0, 0.0, 1.0); }), critical);
  // And the test has power: the normal draws are not those of a 20 % wider spread.
  EXPECT_GT(ksDistance(normal, [&](double x) { return phi((x - 1.0) / 0.12); }), critical);
  // The three factors are independent streams: their ranks do not correlate.
  double cross = 0.0;
  for (std::size_t i = 0; i < normal.size(); ++i) cross += (normal[i] - 1.0) / 0.1 * ((uniform[i] - 14.0) / (12.0 / std::sqrt(12.0)));
  EXPECT_LT(std::abs(cross / static_cast<double>(normal.size())), 4.0 / std::sqrt(2000.0));
}

TEST(CampaignFile, DrawsDependOnlyOnSeedAndCase) {
  RandomFactor f{"damper.c_nom_scale", Distribution::kNormal, 1.0, 0.1, 2};
  EXPECT_EQ(drawFactor(f, 5, 17), drawFactor(f, 5, 17));
  EXPECT_NE(drawFactor(f, 5, 17), drawFactor(f, 6, 17));
  EXPECT_NE(drawFactor(f, 5, 17), drawFactor(f, 5, 18));
  // The same case of a campaign with more samples draws the same values.
  const Campaign small = loadCampaign(writeCampaign("s4.toml", "samples = 4\n[random]\nroad.speed = { distribution = \"uniform\", min = 8.0, max = 20.0 }\n"));
  const Campaign large = loadCampaign(writeCampaign("s9.toml", "samples = 9\n[random]\nroad.speed = { distribution = \"uniform\", min = 8.0, max = 20.0 }\n"));
  for (std::size_t i = 0; i < small.cases.size(); ++i) {
    EXPECT_EQ(small.cases[i].spec.drive.road.speed, large.cases[i].spec.drive.road.speed);
    EXPECT_EQ(small.cases[i].spec.drive.sensors.seed, large.cases[i].spec.drive.sensors.seed);
  }
  EXPECT_NE(small.cases[0].spec.drive.sensors.seed, small.cases[1].spec.drive.sensors.seed);
}

TEST(CampaignFile, BadFilesNameTheFileAndTheKey) {
  struct Bad {
    std::string body, key, what;
  };
  const std::vector<Bad> bad = {
      {"[grid]\ndamper.c_nom_scal = [1.0]\n", "grid.damper.c_nom_scal", "unknown key"},
      {"[grid]\nwheel.size = [1.0]\n", "grid.wheel", "unknown key"},
      {"[grid]\nfault.size = []\n", "grid.fault.size", "empty range"},
      {"[random]\nroad.speed = { distribution = \"uniform\", min = 12.0, max = 12.0 }\n", "random.road.speed.max", "empty"},
      {"[random]\ndamper.c_nom_scale = { distribution = \"normal\", mean = 1.0, sd = -0.1 }\n", "random.damper.c_nom_scale.sd", ">= 0"},
      {"[random]\ndamper.tau_scale = { distribution = \"lognormal\", median = 1.0, sigma = -1 }\n", "random.damper.tau_scale.sigma", ">= 0"},
      {"[grid]\nfault.size = [1.5]\n", "grid.fault.size", "[0, 1]"},
      {"[grid]\nroad.class = [\"Z\"]\n", "grid.road.class", "expected one of"},
      {"[random]\nroad.speed = { distribution = \"uniform\", min = 1.0, max = 2.0, per_corner = true }\n", "per_corner", "not supported"},
      {"[grid]\nroad.file = [\"no-such-road.csv\"]\n", "grid.road.file", "does not exist"},
      {"[grid]\nduty.file = [\"bad-duty.csv\"]\n", "grid.duty.file", "cannot be used"},
      {"[random]\nroad.file = { distribution = \"uniform\", min = 1.0, max = 2.0 }\n", "random.road.file", "[grid]"},
      {"[grid]\nduty.constant = [1.5]\n", "grid.duty.constant", "[0, 1]"},
      {"[grid]\nsensors.sample_rate_scale = [0.0]\n", "grid.sensors.sample_rate_scale", "> 0"},
      {"[random]\nsensors.z_def_offset = { distribution = \"normal\", mean = 0.0, sd = -1e-3 }\n", "random.sensors.z_def_offset.sd", ">= 0"},
      {"[grid]\nroad.file = [\"road.csv\"]\nroad.frequency = [3.0]\n", "road.file", "a road of its own"},
      {"samplez = 3\n", "samplez", "unknown key"},
      {"duration = 8.0\n[grid]\nfault.onset = [4.0, 9.0]\nfault.size = [0.2]\n", "fault.onset", "not before the end"},
      // found by the campaign fuzzer: every case is built on reading, so the count is bounded first
      {"samples = 100000000\n", "samples", "at most 100000"},
      // found by the campaign fuzzer: 3 x 174763 cases, read whole, passed 2 GB (about 3 KB a case)
      {"samples = 174763\n[grid]\nfault.size = [0.0, 0.2, 0.5]\n", "samples", "524289 cases"},
      {"samples = 33334\n[grid]\nfault.size = [0.0, 0.2, 0.5]\n", "samples", "100002 cases"},  // one past the bound
      {"samples = 101\n[grid]\nfault.size = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]\n"
       "fault.onset = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]\n"
       "road.frequency = [3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0]\n", "samples", "split the study"},
  };
  writeFile("road.csv", "t,z_r\n0,0\n100,0.1\n");
  writeFile("bad-duty.csv", "t,d_c\n0,0.2\n1,1.7\n");  // a duty cycle above 1
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string path = writeCampaign("bad" + std::to_string(i) + ".toml", bad[i].body);
    const std::string message = loadError(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(bad[i].key), std::string::npos) << message;
    EXPECT_NE(message.find(bad[i].what), std::string::npos) << message;
  }
}

// A caller's smaller bound (the fuzz harness's) refuses a file one case past it, names it, and reads the file
// at it whole; a larger one is held to the users' bound.
TEST(CampaignFile, ACallersCaseBoundIsKeptExactly) {
  const std::string path = writeCampaign("bound.toml", "samples = 4\n[grid]\nfault.size = [0.0, 0.2, 0.5]\n");
  EXPECT_EQ(loadCampaign(path, 12).cases.size(), 12u);
  try {
    (void)loadCampaign(path, 11);
    ADD_FAILURE() << "12 cases read with a bound of 11";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 11"), std::string::npos) << e.what();
  }
  const std::string over = writeCampaign("over.toml", "samples = 33334\n[grid]\nfault.size = [0.0, 0.2, 0.5]\n");
  try {
    (void)loadCampaign(over, 10 * kMaxCampaignCases);
    ADD_FAILURE() << "a caller raised the bound past kMaxCampaignCases";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 100000"), std::string::npos) << e.what();
  }
}

TEST(CampaignFile, ShippedCampaignsAndTheStressCaseSet) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  const std::string dir = std::string(LPVFE_SOURCE_DIR) + "/campaigns/";
  const Campaign quick = loadCampaign(dir + "quick.toml");
  EXPECT_GE(quick.cases.size(), 24u);
  EXPECT_LE(quick.cases.size(), 60u);
  for (const CampaignCase& k : quick.cases) EXPECT_EQ(k.spec.drive.duration, 12.0);
  EXPECT_GE(loadCampaign(dir + "robustness.toml").cases.size(), 1000u);
  // The stress cases are a case set of the campaign runner: the same specs as `lpvfe stress` runs.
  const io::StressCampaign stress = io::loadStressCampaign(std::string(LPVFE_SOURCE_DIR) + "/scenarios/stress/stress.toml");
  const Campaign all = loadCampaign(dir + "stress.toml");
  const Campaign subset = loadCampaign(dir + "stress-quick.toml");
  ASSERT_EQ(all.cases.size(), stress.cases.size());
  EXPECT_TRUE(all.calibrate);
  std::size_t quick_cases = 0;
  for (std::size_t i = 0; i < stress.cases.size(); ++i) {
    EXPECT_EQ(all.cases[i].name, stress.cases[i].name);
    EXPECT_EQ(all.cases[i].spec.drive.plant_damper.c_nom_scale, stress.cases[i].drive.plant_damper.c_nom_scale);
    EXPECT_EQ(all.cases[i].spec.decay_rate, stress.cases[i].decay_rate);
    if (stress.cases[i].quick) {
      EXPECT_EQ(subset.cases.at(quick_cases++).name, stress.cases[i].name);
    }
  }
  EXPECT_EQ(subset.cases.size(), quick_cases);
}

TEST(CampaignFile, CliExitsTwoBeforeAnyCase) {
  const std::string path = writeCampaign("cli-bad.toml", "[grid]\nfault.size = [0.2]\n[random]\ndamper.c_nom_scale = { distribution = \"normal\", mean = 1.0, sd = -0.05 }\n");
  const fs::path out = fs::path(path).parent_path() / "cli-bad-out";
  const fs::path err = fs::path(path).parent_path() / "cli-bad.err";
  const std::string command = std::string(LPVFE_CLI) + " campaign " + path + " --out " + out.string() + " 2> " + err.string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("random.damper.c_nom_scale.sd"), std::string::npos) << text;
  EXPECT_NE(text.find(path), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out / "cases")) << "no case may run";
}

// The factors added for the robustness issue reach the plant: the simulated drive of the case has the road
// of the file, the duty of the factor, the offsets on its measurements and the scaled sample rate.
TEST(CampaignFile, FileRoadOffsetsAndSampleRateReachThePlant) {
  writeFile("ramp-road.csv", "t,z_r\n0,0\n10,0.01\n");  // z_r = 1 mm/s x t
  const Campaign c = loadCampaign(writeCampaign("factors.toml",
                                                "duration = 2.0\n[grid]\nfault.size = [0.0]\nsensors.z_def_offset = [0.002]\n"
                                                "sensors.zs_ddot_offset = [-0.3]\nsensors.sample_rate_scale = [2.0]\n"
                                                "road.file = [\"ramp-road.csv\"]\nduty.constant = [0.35]\n"));
  ASSERT_EQ(c.cases.size(), 1u);
  const sim::Scenario& drive = c.cases[0].spec.drive;
  EXPECT_EQ(factor(c.cases[0], "road.file").text, "ramp-road.csv");  // the tables show the name as given
  EXPECT_EQ(drive.dt, 0.0005);  // the base's 1 ms at twice the rate
  const io::TimeSeries run = sim::simulatePlant(drive);
  const auto& t = run.column("t");
  ASSERT_EQ(run.rows(), 4001u);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 0.0005);
  for (std::size_t k = 0; k < run.rows(); k += 500) {
    EXPECT_NEAR(run.column("z_r")[k], 0.001 * t[k], 1e-15) << "the road of the file at t = " << t[k];
    EXPECT_EQ(run.column("d_c")[k], 0.35);
  }
  std::vector<double> z_error, a_error;
  for (std::size_t k = 0; k < run.rows(); ++k) {
    z_error.push_back(run.column("z_def")[k] - run.column("z_def_true")[k]);
    a_error.push_back(run.column("zs_ddot")[k] - run.column("zs_ddot_true")[k]);
  }
  // The offsets, within 4 standard errors of the noise (sd 1e-4 m and 0.05 m/s^2 over 4001 samples).
  EXPECT_NEAR(mean(z_error), 0.002, 4 * 1e-4 / std::sqrt(4001.0));
  EXPECT_NEAR(mean(a_error), -0.3, 4 * 0.05 / std::sqrt(4001.0));

  // A duty profile from a file, and offsets drawn per case from their distribution.
  writeFile("duty-steps.csv", "t,d_c\n0,0.1\n1,0.1\n1.001,0.35\n10,0.35\n");
  const Campaign d = loadCampaign(writeCampaign("duty.toml", "duration = 2.0\nsamples = 1000\n[grid]\nfault.size = [0.0]\nduty.file = [\"duty-steps.csv\"]\n"
                                                             "[random]\nsensors.z_def_offset = { distribution = \"normal\", mean = 0.001, sd = 0.0005 }\n"));
  ASSERT_EQ(d.cases.size(), 1000u);
  const io::TimeSeries duty_run = sim::simulatePlant(d.cases[0].spec.drive);
  EXPECT_EQ(duty_run.column("d_c")[500], 0.1);   // t = 0.5 s
  EXPECT_EQ(duty_run.column("d_c")[1500], 0.35);  // t = 1.5 s
  std::vector<double> offsets;
  for (const CampaignCase& k : d.cases) offsets.push_back(k.spec.drive.sensors.z_def_offset);
  const auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  EXPECT_LT(ksDistance(offsets, [&](double x) { return phi((x - 0.001) / 0.0005); }), 1.95 / std::sqrt(1000.0));
}

}  // namespace
}  // namespace lpvfe::campaign
