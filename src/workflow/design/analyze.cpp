#include "lpvfe/workflow/design/analyze.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lpvfe/error.h"
#include "lpvfe/io/output_transaction.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/lti/frequency_response.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::workflow {
namespace {

std::string rhoName(double rho) {
  std::ostringstream s;
  s << "rho_" << std::setprecision(6) << rho;
  return s.str();
}

void writeSigma(const std::vector<lpv::SigmaCurve>& curves, const std::vector<double>& omegas, const std::string& path) {
  io::TimeSeries table;
  table.source = path;
  table.add("omega", omegas);
  for (const auto& curve : curves) {
    if (curve.status == "ok") table.add(rhoName(curve.rho), curve.sigma);
  }
  io::writeTimeSeriesCsv(table, path);
}

void writeVerification(const lpv::VerificationReport& report, const std::string& path) {
  io::TimeSeries table;
  table.source = path;
  std::vector<double> rho, in_scope, frozen, unobservable, abscissa, h2, hinf, ok;
  for (const auto& p : report.points) {
    rho.push_back(p.rho);
    in_scope.push_back(p.in_scope);
    frozen.push_back(p.alpha_frozen);
    unobservable.push_back(p.alpha_unobservable);
    abscissa.push_back(p.spectral_abscissa);
    h2.push_back(p.h2);
    hinf.push_back(p.hinf);
    ok.push_back(p.ok());
  }
  table.add("rho", rho);
  table.add("in_scope", in_scope);
  table.add("alpha_frozen", frozen);
  table.add("alpha_unobservable", unobservable);
  table.add("spectral_abscissa", abscissa);
  table.add("h2", h2);
  table.add("hinf", hinf);
  table.add("ok", ok);
  io::writeTimeSeriesCsv(table, table.source);
}

io::Json curvesJson(const std::vector<lpv::SigmaCurve>& curves) {
  io::Json list = io::Json::array();
  for (const auto& c : curves) {
    io::Json entry = {{"rho", c.rho}, {"status", c.status}};
    if (c.status == "ok") entry["peak"] = c.peak;
    list.push_back(entry);
  }
  return list;
}

std::string boundText(double bound) {
  if (!std::isfinite(bound)) return "none (not certified)";
  std::ostringstream text;
  text << bound;
  return text.str();
}

// The gains file's design problem again (model, range, decay, pole regions, performance output), as the
// weighted-sum objective at each theta, each design verified on its own (Remark 5.1's front with the frozen
// norms beside the bounds: docs/synthesis.md, "Objectives").
std::vector<ParetoFrontPoint> paretoFront(const io::GainsFile& gains, const lpv::ObserverDesign& file_design,
                                          const AnalyzeOptions& options) {
  const lpv::RoadModel road = gains.road_model == io::RoadKind::kSine ? lpv::sineRoadModel(gains.road_parameter)
                                                                      : lpv::firstOrderRoadModel(gains.road_parameter);
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(
      gains.vehicle.corner, road, lpv::NoiseWeights{gains.noise_z_def, gains.noise_zs_ddot, gains.noise_road, gains.noise_force});
  lpv::SynthesisSettings settings = file_design.settings;
  settings.gamma_inf = 0.0;  // the weighted sum makes the level a variable
  std::vector<ParetoFrontPoint> front(static_cast<std::size_t>(options.pareto_points));
  std::vector<lpv::ParetoPoint> sweep;
  try {
    sweep = lpv::paretoSweep(model, vehicle::forceRange(gains.vehicle.damper), settings, options.pareto_points);
  } catch (const std::invalid_argument& error) {  // settings of an edited file the synthesis refuses
    for (int i = 0; i < options.pareto_points; ++i) {
      front[static_cast<std::size_t>(i)].theta = lpv::paretoTheta(i, options.pareto_points);
      front[static_cast<std::size_t>(i)].status = error.what();
    }
    return front;
  }
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const lpv::ParetoPoint& swept = sweep[i];
    ParetoFrontPoint& point = front[i];
    point.theta = swept.theta;
    point.ok = swept.ok;
    point.status = swept.status;
    if (!swept.ok) continue;
    point.trace_n = swept.trace_n;
    point.gamma_inf = swept.gamma_inf;
    point.certified_h2 = swept.design.certified.h2;
    point.certified_hinf = swept.design.certified.hinf;
    const lpv::VerificationReport report = lpv::verifyDesign(swept.design, options.pareto_verification_points);
    point.worst_frozen_h2 = report.worst_h2_in_scope;
    point.worst_frozen_hinf = report.worst_hinf_in_scope;
    point.failures_in_scope = report.failures_in_scope;
  }
  return front;
}

void writePareto(const std::vector<ParetoFrontPoint>& front, const std::string& path) {
  io::TimeSeries table;
  table.source = path;
  std::vector<double> theta, ok, trace_n, gamma_inf, certified_h2, certified_hinf, frozen_h2, frozen_hinf, failures;
  for (const ParetoFrontPoint& p : front) {
    // nan: no design, or a bound the certification could not give (+inf)
    const auto value = [&p](double v) { return p.ok && std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN(); };
    theta.push_back(p.theta);
    ok.push_back(p.ok);
    trace_n.push_back(value(p.trace_n));
    gamma_inf.push_back(value(p.gamma_inf));
    certified_h2.push_back(value(p.certified_h2));
    certified_hinf.push_back(value(p.certified_hinf));
    frozen_h2.push_back(value(p.worst_frozen_h2));
    frozen_hinf.push_back(value(p.worst_frozen_hinf));
    failures.push_back(p.failures_in_scope);
  }
  table.add("theta", theta);
  table.add("ok", ok);
  table.add("trace_n", trace_n);
  table.add("gamma_inf", gamma_inf);
  table.add("certified_h2", certified_h2);
  table.add("certified_hinf", certified_hinf);
  table.add("worst_frozen_h2", frozen_h2);
  table.add("worst_frozen_hinf", frozen_hinf);
  table.add("failures_in_scope", failures);
  io::writeTimeSeriesCsv(table, table.source);
}

}  // namespace

void checkAnalyzeOptions(const AnalyzeOptions& options) {
  if (options.pareto_points < 0 || options.pareto_points == 1)
    throw InputError("--pareto must be 0 (no front) or at least 2 points, got " + std::to_string(options.pareto_points));
  if (options.pareto_verification_points < 3)
    throw InputError("the Pareto front's verification needs at least 3 points, got " + std::to_string(options.pareto_verification_points));
  if (options.points < 3) throw InputError("--points must be at least 3, got " + std::to_string(options.points));
  if (!(std::isfinite(options.rate_bound) && options.rate_bound >= 0.0)) {
    std::ostringstream text;
    text << "--rate-bound must be finite and >= 0 N/s (0: the damper's own), got " << options.rate_bound;
    throw InputError(text.str());
  }
}

AnalyzeResult analyze(const io::GainsFile& gains, const AnalyzeOptions& options) {
  checkAnalyzeOptions(options);
  const lpv::ObserverDesign design = lpv::designFromGainsFile(gains);
  AnalyzeResult result;
  result.report = lpv::verifyDesign(design, options.points);
  // The CSVs (three, four with the front) appear together or not at all, and a directory made for them is
  // removed on failure.
  io::OutputTransaction outputs;
  outputs.createDirectories(options.out);
  writeVerification(result.report, options.out + "/verification.csv");
  const std::vector<double> omegas = lti::logspace(0.1, 1e4, 400);
  result.figure_rhos = lpv::figureRhoValues(design.settings.rho_max);
  result.road_curves = lpv::sigmaCurves(design, result.figure_rhos, omegas, lpv::ErrorInput::kRoadError);
  result.noise_curves = lpv::sigmaCurves(design, result.figure_rhos, omegas, lpv::ErrorInput::kNoise);
  writeSigma(result.road_curves, omegas, options.out + "/sigma_road_error.csv");
  writeSigma(result.noise_curves, omegas, options.out + "/sigma_noise.csv");
  if (design.settings.scheduling == lpv::Scheduling::kBanded) {
    const double rate = options.rate_bound > 0.0 ? options.rate_bound : lpv::damperForceRateBound(gains.vehicle.damper);
    result.rate_bounded = lpv::certifyRateBoundedHinf(design, rate);
  }
  if (options.pareto_points > 0) {
    result.pareto = paretoFront(gains, design, options);
    writePareto(result.pareto, options.out + "/pareto.csv");
  }
  outputs.commit();
  return result;
}

void printAnalysis(const AnalyzeResult& result, const io::GainsFile& gains, const std::string& gains_path,
                   const AnalyzeOptions& options, std::ostream& text) {
  const lpv::VerificationReport& report = result.report;
  text << "gains " << gains_path << ": " << io::toName(gains.scheduling) << " design for " << gains.vehicle.name << ", made by lpvfe "
       << gains.software_version << " on " << gains.created << "\n"
       << "bounds: trace(N) = " << gains.trace_n << ", gamma_inf = " << gains.gamma_inf << " 1/m, decay rate "
       << gains.decay_rate << " 1/s\n"
       << "certified bounds of the delivered gains (the frozen norms are checked against the tighter): ||T_nu||_2 <= "
       << boundText(gains.certified_h2) << ", ||T_dw||_inf <= " << boundText(gains.certified_hinf) << " 1/m\n\n"
       << std::setw(10) << "rho (N)" << std::setw(10) << "scope" << std::setw(14) << "max Re(eig)" << std::setw(13)
       << "||T_nu||_2" << std::setw(15) << "||T_dw||_inf" << "  verdict\n";
  // The table shows the figure rhos and the band edges; the CSV has every point.
  std::vector<double> shown = result.figure_rhos;
  if (gains.rho_eps > 0.0) {
    shown.push_back(gains.rho_eps);
    shown.push_back(-gains.rho_eps);
  }
  std::sort(shown.begin(), shown.end());
  for (double r : shown) {
    const auto& p = *std::min_element(report.points.begin(), report.points.end(),
                                      [r](const auto& a, const auto& b) { return std::abs(a.rho - r) < std::abs(b.rho - r); });
    std::string verdict = p.ok() ? "ok" : "FAILS";
    if (p.alpha_frozen) verdict += " (alpha frozen: held, not driven)";
    if (p.alpha_unobservable) verdict += " (alpha unobservable: eigenvalue at 0)";
    if (!p.in_scope) verdict += " [no guarantee claimed]";
    text << std::setw(10) << p.rho + 0.0 /* no "-0" */ << std::setw(10) << (p.in_scope ? "yes" : "no") << std::setw(14) << p.spectral_abscissa
         << std::setw(13) << p.h2 << std::setw(15) << p.hinf << "  " << verdict << "\n";
  }
  text << "\n" << report.points.size() << " frozen rho values checked: " << report.failures_in_scope
       << " failures where the design claims its guarantee, " << report.failures_out_of_scope << " outside\n"
       << gains.guarantee << "\n";
  if (result.rate_bounded) {
    const lpv::RateBoundedHinf& r = *result.rate_bounded;
    text << "rho of one sign varying at |rho'| <= " << r.rate_bound << " N/s (a parameter-dependent Lyapunov function): ||T_dw||_inf <= "
         << boundText(r.hinf) << " 1/m, " << r.ratio() << " x the worst frozen norm " << r.worst_frozen_hinf
         << " (not across a sign change of rho: there the certified bound above holds)\n";
  }
  if (!result.pareto.empty()) {
    text << "\nPareto front (theta trace(N) + (1 - theta) gamma_inf; each design verified on its own):\n"
         << std::setw(7) << "theta" << std::setw(13) << "trace(N)" << std::setw(13) << "gamma_inf" << std::setw(14)
         << "cert. H2" << std::setw(14) << "frozen H2" << std::setw(14) << "cert. H-inf" << std::setw(14) << "frozen H-inf\n";
    for (const ParetoFrontPoint& p : result.pareto) {
      text << std::setw(7) << p.theta;
      if (p.ok) {
        text << std::setw(13) << p.trace_n << std::setw(13) << p.gamma_inf << std::setw(14) << p.certified_h2 << std::setw(14)
             << p.worst_frozen_h2 << std::setw(14) << p.certified_hinf << std::setw(14) << p.worst_frozen_hinf
             << (p.failures_in_scope > 0 ? "  FAILS its verification" : "") << "\n";
      } else {
        text << "  no design: " << p.status << "\n";
      }
    }
  }
  text << "wrote " << options.out << "/{verification,sigma_road_error,sigma_noise" << (result.pareto.empty() ? "" : ",pareto")
       << "}.csv\n";
}

io::Json summaryJson(const AnalyzeResult& result, const io::GainsFile& gains, const std::string& gains_path,
                     const AnalyzeOptions& options) {
  const lpv::VerificationReport& report = result.report;
  io::Json j;
  j["gains"] = gains_path;
  j["scheduling"] = io::toName(gains.scheduling);
  j["trace_n"] = gains.trace_n;
  j["gamma_inf"] = gains.gamma_inf;
  // null: not certified (or a gains file from before lpvfe stored them)
  j["certified_h2"] = std::isfinite(gains.certified_h2) ? io::Json(gains.certified_h2) : io::Json(nullptr);
  j["certified_hinf"] = std::isfinite(gains.certified_hinf) ? io::Json(gains.certified_hinf) : io::Json(nullptr);
  j["verification"] = {{"points", report.points.size()},
                       {"failures_in_scope", report.failures_in_scope},
                       {"failures_out_of_scope", report.failures_out_of_scope},
                       {"guarantee_holds", report.guaranteeHolds()},
                       {"worst_abscissa_in_scope", report.worst_abscissa_in_scope},
                       {"worst_h2_in_scope", report.worst_h2_in_scope},
                       {"worst_hinf_in_scope", report.worst_hinf_in_scope}};
  if (result.rate_bounded) {
    const lpv::RateBoundedHinf& r = *result.rate_bounded;
    j["rate_bounded_hinf"] = {{"rate_bound", r.rate_bound},
                              {"bound", r.ok() ? io::Json(r.hinf) : io::Json(nullptr)},
                              {"worst_frozen", r.worst_frozen_hinf},
                              {"ratio", r.ok() ? io::Json(r.ratio()) : io::Json(nullptr)},
                              {"scope", "rho of one sign in [rho_eps, rho_max], |rho'| <= rate_bound"}};
  } else {
    j["rate_bounded_hinf"] = nullptr;
  }
  j["figure_6"] = curvesJson(result.road_curves);
  j["figure_7"] = curvesJson(result.noise_curves);
  if (result.pareto.empty()) {
    j["pareto"] = nullptr;
  } else {
    io::Json front = io::Json::array();
    for (const ParetoFrontPoint& p : result.pareto) {
      // null: no design, or a bound the certification could not give (+inf)
      const auto value = [&p](double v) { return p.ok && std::isfinite(v) ? io::Json(v) : io::Json(nullptr); };
      front.push_back({{"theta", p.theta}, {"ok", p.ok}, {"status", p.status}, {"trace_n", value(p.trace_n)},
                       {"gamma_inf", value(p.gamma_inf)}, {"certified_h2", value(p.certified_h2)},
                       {"certified_hinf", value(p.certified_hinf)}, {"worst_frozen_h2", value(p.worst_frozen_h2)},
                       {"worst_frozen_hinf", value(p.worst_frozen_hinf)}, {"failures_in_scope", p.failures_in_scope}});
    }
    j["pareto"] = front;
  }
  j["out"] = options.out;
  return j;
}

}  // namespace lpvfe::workflow
