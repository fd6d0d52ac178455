// Damper identification on synthetic bench logs with known parameters (synthetic_damper.h): accuracy, 95 %
// confidence intervals, robustness to outliers, identifiability reports, and the data checks.
#include "lpvfe/ident/damper_identification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "ident/synthetic_damper.h"
#include "lpvfe/error.h"

namespace lpvfe::ident {
namespace {

using testing::SyntheticLogOptions;
using testing::syntheticLog;
using testing::testTruth;

std::array<double, kParameterCount> truthArray(const vehicle::DamperParameters& d) {
  return {d.k_nom, d.c_nom, d.beta1, d.beta2, d.tau};
}

double worstRelativeError(const IdentificationResult& result, const vehicle::DamperParameters& truth) {
  const auto expected = truthArray(truth);
  double worst = 0.0;
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    worst = std::max(worst, std::abs(result.parameters[j].value - expected[j]) / expected[j]);
  }
  return worst;
}

std::string describe(const IdentificationResult& result) {
  std::ostringstream text;
  for (const ParameterEstimate& p : result.parameters) {
    text << p.name << " = " << p.value << " +- " << p.standard_error << " [" << p.ci_low << ", " << p.ci_high
         << "] " << (p.identifiable ? "" : p.reason) << "\n";
  }
  text << "rmse " << result.rmse << " N, fit " << result.fit_percent << " %, " << result.brief_report;
  return text.str();
}

std::vector<double>& forceColumn(io::TimeSeries& series) {
  for (std::size_t i = 0; i < series.names.size(); ++i) {
    if (series.names[i] == "F_ER") return series.columns[i];
  }
  throw std::logic_error("no F_ER column");
}

// One log shared by the accuracy tests (generating it is the slow part under sanitizers).
const io::TimeSeries& standardLog() {
  static const io::TimeSeries series = [] {
    SyntheticLogOptions options{testTruth()};
    options.duration = 20.0;
    return syntheticLog(options);
  }();
  return series;
}

TEST(DamperIdentification, RecoversKnownParametersWithin2PercentAndTheirConfidenceIntervalsCoverThem) {
  const DamperLog log = makeDamperLog(standardLog());
  EXPECT_FALSE(log.rate_measured);
  const IdentificationResult result = identifyDamper(log, vehicle::DamperParameters{});
  SCOPED_TRACE(describe(result));
  const auto truth = truthArray(testTruth());
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    const ParameterEstimate& p = result.parameters[j];
    SCOPED_TRACE(p.name);
    EXPECT_TRUE(p.identifiable) << p.reason;
    EXPECT_NEAR(p.value, truth[j], 0.02 * truth[j]);
    EXPECT_LE(p.ci_low, truth[j]);
    EXPECT_GE(p.ci_high, truth[j]);
    EXPECT_GT(p.standard_error, 0.0);
    EXPECT_LT(p.standard_error, 0.02 * truth[j]);  // the interval is informative, not just wide
  }
  EXPECT_TRUE(result.converged) << result.brief_report;
  EXPECT_GT(result.fit_percent, 90.0);
  EXPECT_NEAR(result.fit_percent, 100.0 * (1.0 - result.nrmse), 1e-9);
  // Residuals are the force sensor's noise (0.3 N).
  EXPECT_NEAR(result.rmse, 0.3, 0.03);
  EXPECT_NEAR(result.residual_std, 0.3, 0.05);
  EXPECT_EQ(result.t.size(), log.size());
  EXPECT_EQ(result.force_model.size(), log.size());
  EXPECT_EQ(result.duty_levels.size(), 6u);
  EXPECT_FALSE(result.brief_report.empty());
}

TEST(DamperIdentification, RobustLossWithstandsOutliersThatSpoilAPlainLeastSquaresFit) {
  io::TimeSeries series = standardLog();
  std::vector<double>& force = forceColumn(series);
  std::mt19937_64 engine(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::size_t spikes = 0;
  for (double& f : force) {
    if (uniform(engine) < 0.02) {  // 2 % of the samples: +-30 N spikes
      f += uniform(engine) < 0.5 ? 30.0 : -30.0;
      ++spikes;
    }
  }
  ASSERT_GT(spikes, 300u);
  const DamperLog log = makeDamperLog(series);
  const IdentificationResult robust = identifyDamper(log, vehicle::DamperParameters{});
  SCOPED_TRACE(describe(robust));
  const auto truth = truthArray(testTruth());
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    SCOPED_TRACE(robust.parameters[j].name);
    EXPECT_TRUE(robust.parameters[j].identifiable);
    EXPECT_NEAR(robust.parameters[j].value, truth[j], 0.05 * truth[j]);
  }
  IdentificationOptions plain;
  plain.loss = RobustLoss::kSquared;
  const IdentificationResult squared = identifyDamper(log, vehicle::DamperParameters{}, plain);
  SCOPED_TRACE(describe(squared));
  const double robust_error = worstRelativeError(robust, testTruth());
  const double squared_error = worstRelativeError(squared, testTruth());
  EXPECT_GT(squared_error, 2.0 * robust_error) << "robust " << robust_error << ", squared " << squared_error;
}

TEST(DamperIdentification, MeasuredRateColumnIsUsedAsIs) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 8.0;
  options.rate_noise = 1e-3;  // m/s
  const DamperLog log = makeDamperLog(syntheticLog(options));
  EXPECT_TRUE(log.rate_measured);
  const IdentificationResult result = identifyDamper(log, vehicle::DamperParameters{});
  const auto truth = truthArray(testTruth());
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    SCOPED_TRACE(result.parameters[j].name);
    EXPECT_NEAR(result.parameters[j].value, truth[j], 0.03 * truth[j]);
  }
}

TEST(DamperIdentification, ConstantDutyLeavesBeta2NotIdentifiableAndHeldAtItsPrior) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 6.0;
  options.duty_levels = {0.25};
  const DamperLog log = makeDamperLog(syntheticLog(options));
  IdentificationOptions fit;
  fit.prior_source = "test prior";
  const vehicle::DamperParameters prior;  // beta2 = 1
  const IdentificationResult result = identifyDamper(log, prior, fit);
  const ParameterEstimate& beta2 = result.parameter(kBeta2);
  EXPECT_FALSE(beta2.identifiable);
  EXPECT_EQ(beta2.value, prior.beta2);
  EXPECT_TRUE(std::isnan(beta2.standard_error));
  EXPECT_TRUE(std::isnan(beta2.ci_low));
  EXPECT_NE(beta2.reason.find("one nonzero duty level"), std::string::npos) << beta2.reason;
  EXPECT_NE(beta2.note.find("test prior"), std::string::npos) << beta2.note;
  EXPECT_EQ(result.damper.beta2, prior.beta2);
  // beta1 is then fitted so that beta1 d_c^1 equals the true controlled force at that level.
  const ParameterEstimate& beta1 = result.parameter(kBeta1);
  EXPECT_TRUE(beta1.identifiable);
  EXPECT_NE(beta1.note.find("beta2 held"), std::string::npos) << beta1.note;
  EXPECT_NEAR(beta1.value * 0.25, 30.0 * std::pow(0.25, 1.3), 0.03 * 30.0 * std::pow(0.25, 1.3));
  EXPECT_NEAR(result.parameter(kCNom).value, 65.0, 0.03 * 65.0);
}

TEST(DamperIdentification, ZeroDutyLeavesBeta1AndBeta2NotIdentifiable) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 6.0;
  options.duty_levels = {0.0};
  const DamperLog log = makeDamperLog(syntheticLog(options));
  const vehicle::DamperParameters prior;
  const IdentificationResult result = identifyDamper(log, prior);
  for (ParameterIndex j : {kBeta1, kBeta2}) {
    const ParameterEstimate& p = result.parameter(j);
    SCOPED_TRACE(p.name);
    EXPECT_FALSE(p.identifiable);
    EXPECT_NE(p.reason.find("d_c = 0"), std::string::npos) << p.reason;
    EXPECT_TRUE(std::isnan(p.standard_error));
  }
  EXPECT_EQ(result.damper.beta1, prior.beta1);
  EXPECT_EQ(result.damper.beta2, prior.beta2);
  EXPECT_TRUE(result.parameter(kCNom).identifiable);
  EXPECT_NEAR(result.parameter(kCNom).value, 65.0, 0.03 * 65.0);
  EXPECT_NEAR(result.parameter(kTau).value, 0.015, 0.05 * 0.015);
}

// Every parameter held at its prior, each with a reason containing `why`.
void expectNothingIdentified(const IdentificationResult& result, const std::string& why) {
  for (const ParameterEstimate& p : result.parameters) {
    SCOPED_TRACE(p.name);
    EXPECT_FALSE(p.identifiable);
    EXPECT_EQ(p.value, p.prior);
    EXPECT_NE(p.reason.find(why), std::string::npos) << p.reason;
  }
}

TEST(DamperIdentification, NoMotionIdentifiesNothing) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 3.0;
  options.motion_scale = 0.0;
  const DamperLog log = makeDamperLog(syntheticLog(options));
  const vehicle::DamperParameters prior;
  expectNothingIdentified(identifyDamper(log, prior), "no motion");
}

// A log whose force column never changes (a disconnected sensor, a zero-filled column) identifies nothing,
// with the reason, instead of parameters at their bounds marked identified.
TEST(DamperIdentification, AConstantForceIdentifiesNothing) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 4.0;
  io::TimeSeries series = syntheticLog(options);
  for (std::size_t i = 0; i < series.names.size(); ++i) {
    if (series.names[i] == "F_ER") std::fill(series.columns[i].begin(), series.columns[i].end(), 0.0);
  }
  expectNothingIdentified(identifyDamper(makeDamperLog(series), vehicle::DamperParameters{}), "the force is constant");
}

// A force of the wrong sign (a load cell mounted the other way): the fit drives c_nom to its lower bound
// 1e-9; a parameter set by its bound is never reported as identified.
TEST(DamperIdentification, AParameterEndingAtItsBoundIsNotIdentified) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 4.0;
  io::TimeSeries series = syntheticLog(options);
  for (std::size_t i = 0; i < series.names.size(); ++i) {
    if (series.names[i] == "F_ER") {
      for (double& f : series.columns[i]) f = -f;
    }
  }
  const IdentificationResult result = identifyDamper(makeDamperLog(series), vehicle::DamperParameters{});
  int at_bound = 0;
  for (const ParameterEstimate& p : result.parameters) {
    const bool bound = p.reason.find("bound") != std::string::npos;
    at_bound += bound ? 1 : 0;
    if (bound) {
      EXPECT_FALSE(p.identifiable) << p.name;
      EXPECT_TRUE(std::isnan(p.standard_error)) << p.name;
    }
  }
  EXPECT_GE(at_bound, 1);
  EXPECT_FALSE(result.parameter(kCNom).identifiable);
  EXPECT_NE(result.parameter(kCNom).reason.find("lower bound"), std::string::npos) << result.parameter(kCNom).reason;
}

TEST(DamperIdentification, AParameterWithNoEffectOnTheForceIsFlaggedFromTheCovariance) {
  // A one-sided motion with the duty constant would be caught by the data rules; here the spring-like term is
  // made invisible instead: z_def oscillates with a tiny amplitude, so k_nom z_def is far below the noise.
  SyntheticLogOptions options{testTruth()};
  options.duration = 3.0;
  options.motion_scale = 0.05;  // 0.5 mm: k_nom z_def ~ 0.02 N against 0.3 N of noise
  options.force_noise = 0.3;
  const DamperLog log = makeDamperLog(syntheticLog(options));
  const IdentificationResult result = identifyDamper(log, vehicle::DamperParameters{});
  const ParameterEstimate& k = result.parameter(kKNom);
  EXPECT_FALSE(k.identifiable);
  EXPECT_NE(k.reason.find("relative standard error"), std::string::npos) << k.reason;
  EXPECT_EQ(k.value, k.prior);
}

TEST(DamperIdentification, ModelRecursionMatchesTheFinelyIntegratedDamper) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 5.0;
  options.z_noise = 0.0;
  options.force_noise = 0.0;
  const io::TimeSeries series = syntheticLog(options);
  const DamperLog log = makeDamperLog(series);
  const std::vector<double> model = simulateDamperForce(log, testTruth());
  const std::vector<double>& truth = series.column("F_ER");
  double sum = 0.0;
  for (std::size_t i = 0; i < model.size(); ++i) sum += (model[i] - truth[i]) * (model[i] - truth[i]);
  // Exact sign changes fall between samples; the rest of the recursion is exact to O(h^2).
  EXPECT_LT(std::sqrt(sum / static_cast<double>(model.size())), 0.05);
}

TEST(DamperLogChecks, BadDataNamesTheColumnAndTheRow) {
  SyntheticLogOptions options{testTruth()};
  options.duration = 0.1;
  const io::TimeSeries good = syntheticLog(options);
  const auto expectMessage = [](const io::TimeSeries& series, const std::string& part1, const std::string& part2) {
    try {
      makeDamperLog(series);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(part1), std::string::npos) << message;
      EXPECT_NE(message.find(part2), std::string::npos) << message;
      EXPECT_NE(message.find("synthetic.csv"), std::string::npos) << message;
    }
  };
  io::TimeSeries nan = good;
  nan.columns[1][5] = std::nan("");
  expectMessage(nan, "'z_def'", "row 7");
  io::TimeSeries backwards = good;
  backwards.columns[0][10] = backwards.columns[0][9];
  expectMessage(backwards, "'t'", "row 12");
  io::TimeSeries percent = good;
  percent.columns[2][3] = 25.0;
  expectMessage(percent, "'d_c'", "percentage");
  io::TimeSeries missing;
  missing.source = "synthetic.csv";
  missing.add("t", good.column("t"));
  missing.add("z_def", good.column("z_def"));
  missing.add("d_c", good.column("d_c"));
  expectMessage(missing, "no column 'F_ER'", "columns");
  io::TimeSeries jitter = good;
  jitter.columns[0][20] += 0.3e-3;
  expectMessage(jitter, "'t'", "uniformly");
}

TEST(RobustLossNames, RoundTripAndRejectUnknown) {
  for (RobustLoss loss : {RobustLoss::kSquared, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    EXPECT_EQ(parseRobustLoss(toString(loss)), loss);
  }
  EXPECT_THROW(parseRobustLoss("l1"), InputError);
}

}  // namespace
}  // namespace lpvfe::ident
