// Shared output of `lpvfe identify` and `lpvfe calibrate`. See damper_report.h.
#include "lpvfe/workflow/damper_report.h"

#include <array>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::workflow {

std::string tomlNumber(double value) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  std::string text(buffer, end);
  if (text.find_first_of(".eEni") == std::string::npos) text += ".0";
  return text;
}

std::string shortNumber(double value, int precision) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value) && value > 0.0) return "none";
  std::ostringstream text;
  text.precision(precision);
  text << value;
  return text.str();
}

std::string oneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

std::string commentLine(const std::string& text) {
  if (text.empty()) return {};
  std::string line = "# ";
  line += oneLine(text);
  line += "\n";
  return line;
}

std::string forceLimitText(const ident::ForceLimitEstimate& limit) {
  if (limit.status == "identified") {
    std::string text = shortNumber(limit.value, 6);
    text += " N, 95 % CI [";
    text += shortNumber(limit.ci_low, 5);
    text += ", ";
    text += shortNumber(limit.ci_high, 5);
    text += "]";
    return text;
  }
  if (limit.status == "prior") {
    std::string text = std::isfinite(limit.value) ? shortNumber(limit.value, 6) + " N" : std::string("none");
    text += " (prior)";
    return text;
  }
  return limit.status;
}

namespace {

std::string parameterComment(const ident::ParameterEstimate& p, const std::string& how) {
  std::string text;
  if (!p.identifiable) {
    text = "NOT identifiable from the log (";
    text += p.reason;
    text += "); ";
    text += p.note;
    return oneLine(text);
  }
  text = how;
  text += ": standard error ";
  text += shortNumber(p.standard_error, 3);
  text += " ";
  text += p.unit;
  text += ", 95 % CI [";
  text += shortNumber(p.ci_low, 6);
  text += ", ";
  text += shortNumber(p.ci_high, 6);
  text += "]";
  if (!p.note.empty()) {
    text += "; ";
    text += p.note;
  }
  return oneLine(text);
}

std::string forceLimitComment(const ident::ForceLimitEstimate& limit, const std::string& how) {
  std::string text;
  if (limit.status == "identified") {
    text = how;
    text += " (force-limit test): standard error ";
    text += shortNumber(limit.standard_error, 3);
    text += " N, 95 % CI [";
    text += shortNumber(limit.ci_low, 6);
    text += ", ";
    text += shortNumber(limit.ci_high, 6);
    text += "]; ";
  } else if (limit.status == "prior") {
    text = "from the prior, not identified; ";
  } else {
    text = limit.status;
    text += ", no force limit (force-limit test); ";
  }
  text += limit.note;
  return oneLine(text);
}

}  // namespace

std::string damperTable(const ident::IdentificationResult& result, const std::string& how) {
  std::ostringstream out;
  out << "[damper]\n"
      << "# tau dF/dt + F = k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 sign(z_def_dot),  |F| <= force_max\n";
  const vehicle::DamperParameters& d = result.damper;
  const std::array<double, ident::kParameterCount> values = {d.k_nom, d.c_nom, d.beta1, d.beta2, d.tau};
  for (std::size_t j = 0; j < ident::kParameterCount; ++j) {
    out << result.parameters[j].name << " = " << tomlNumber(values[j]) << "  # "
        << parameterComment(result.parameters[j], how) << "\n";
  }
  if (std::isfinite(d.force_max)) {
    out << "force_max = " << tomlNumber(d.force_max);
  } else {
    out << "force_max = \"none\"";
  }
  out << "  # " << forceLimitComment(result.force_limit, how) << "\n";
  if (d.smooth_sign_velocity > 0.0) {
    out << "smooth_sign_velocity = " << tomlNumber(d.smooth_sign_velocity) << "  # from the prior\n";
  }
  return out.str();
}

void requireSomethingIdentified(const ident::IdentificationResult& result, const std::string& data) {
  std::string reasons;
  for (const ident::ParameterEstimate& p : result.parameters) {
    if (p.identifiable) return;
    reasons += (reasons.empty() ? "" : "; ") + p.name + ": " + p.reason;
  }
  throw InputError(data + ": nothing could be identified (" + reasons + "); no file written");
}

void printIdentification(const ident::IdentificationResult& result, const std::string& command, std::ostream& err) {
  const std::string prefix = command + ": ";
  err << prefix << result.samples << " samples; z_def_dot " << result.rate_source << "\n";
  if (!result.derivative_choice.empty()) err << prefix << result.derivative_choice << "\n";
  if (result.uncertain_sign_rate > 0.0) {
    err << prefix << result.uncertain_sign_samples << " samples with |z_def_dot| < " << result.uncertain_sign_rate
        << " m/s (an uncertain sign): the model restarts there from the measured force\n";
  }
  err << prefix << "duty levels present while moving:";
  for (double level : result.duty_levels) err << " " << level;
  err << "\n";
  err << std::left << std::setw(10) << "param" << std::setw(14) << "estimate" << std::setw(12) << "std err"
      << std::setw(28) << "95 % CI" << std::setw(12) << "prior"
      << "status\n";
  for (const ident::ParameterEstimate& p : result.parameters) {
    std::string interval = "-";
    if (p.identifiable) {
      interval = "[";
      interval += shortNumber(p.ci_low, 5);
      interval += ", ";
      interval += shortNumber(p.ci_high, 5);
      interval += "]";
    }
    std::string valueText = shortNumber(p.value, 6);
    valueText += " ";
    valueText += p.unit;
    err << std::left << std::setw(10) << p.name << std::setw(14) << valueText << std::setw(12)
        << shortNumber(p.standard_error, 3) << std::setw(28) << interval << std::setw(12) << shortNumber(p.prior, 6);
    if (p.identifiable) {
      err << "identified\n";
    } else {
      err << "NOT identifiable: " << p.reason << "\n";
    }
    if (!p.note.empty()) err << "          note: " << p.note << "\n";
  }
  const ident::ForceLimitEstimate& limit = result.force_limit;
  err << std::left << std::setw(10) << "force_max" << forceLimitText(limit) << "  (prior "
      << shortNumber(limit.prior, 6) << ")\n";
  if (!limit.note.empty()) err << "          note: " << limit.note << "\n";
  err << prefix << "fit " << shortNumber(result.fit_percent) << " %, nrmse " << shortNumber(result.nrmse)
      << ", rmse " << shortNumber(result.rmse) << " N; loss " << result.loss << " (scale "
      << shortNumber(result.loss_scale) << " N); " << result.iterations << " iterations\n";
  err << prefix << "Ceres: " << result.brief_report << "\n";
  for (const std::string& warning : result.warnings) err << prefix << "warning: " << warning << "\n";
}

void addIdentificationJson(const ident::IdentificationResult& result, io::Json& summary) {
  summary["samples"] = result.samples;
  summary["rate_source"] = result.rate_source;
  summary["derivative_choice"] = result.derivative_choice;
  summary["uncertain_sign_samples"] = result.uncertain_sign_samples;
  summary["uncertain_sign_rate"] = result.uncertain_sign_rate;
  summary["loss"] = result.loss;
  summary["loss_scale"] = result.loss_scale;
  io::Json estimates, errors, intervals, identifiable, parameters;
  for (const ident::ParameterEstimate& p : result.parameters) {
    estimates[p.name] = p.value;
    errors[p.name] = p.standard_error;
    intervals[p.name] = io::Json::array({p.ci_low, p.ci_high});
    identifiable[p.name] = p.identifiable;
    io::Json detail;
    detail["estimate"] = p.value;
    detail["unit"] = p.unit;
    detail["prior"] = p.prior;
    detail["identifiable"] = p.identifiable;
    detail["standard_error"] = p.standard_error;
    detail["ci95"] = io::Json::array({p.ci_low, p.ci_high});
    detail["reason"] = p.reason;
    detail["note"] = p.note;
    parameters[p.name] = detail;
  }
  const ident::ForceLimitEstimate& limit = result.force_limit;
  // JSON has no infinity: no limit is the string "none".
  const auto limitValue = [](double value) { return std::isfinite(value) ? io::Json(value) : io::Json("none"); };
  estimates["force_max"] = limitValue(limit.value);
  errors["force_max"] = limit.standard_error;
  intervals["force_max"] = io::Json::array({limit.ci_low, limit.ci_high});
  identifiable["force_max"] = limit.identifiable;
  io::Json force_limit;
  force_limit["status"] = limit.status;
  force_limit["value"] = limitValue(limit.value);
  force_limit["identifiable"] = limit.identifiable;
  force_limit["standard_error"] = limit.standard_error;
  force_limit["ci95"] = io::Json::array({limit.ci_low, limit.ci_high});
  force_limit["prior"] = limitValue(limit.prior);
  force_limit["largest_static_force"] = limit.largest_static_force;
  force_limit["excluded_below"] = limit.excluded_below;
  force_limit["cost_no_limit"] = limit.cost_no_limit;
  force_limit["cost_limit"] = limit.cost_limit;
  force_limit["criterion"] = limit.criterion;
  force_limit["penalty"] = limit.penalty;
  force_limit["clipped_fraction"] = limit.clipped_fraction;
  force_limit["candidates"] = limit.candidates;
  force_limit["candidate_gain"] = limit.candidate_gain;
  force_limit["note"] = limit.note;
  summary["estimates"] = estimates;
  summary["standard_errors"] = errors;
  summary["ci95"] = intervals;
  summary["identifiable"] = identifiable;
  summary["parameters"] = parameters;
  summary["force_limit"] = force_limit;
  summary["nrmse"] = result.nrmse;
  summary["fit_percent"] = result.fit_percent;
  summary["rmse"] = result.rmse;
  summary["residual_std"] = result.residual_std;
  summary["iterations"] = result.iterations;
  summary["converged"] = result.converged;
  summary["brief_report"] = result.brief_report;
  summary["duty_levels"] = result.duty_levels;
  summary["saturated_fraction"] = result.saturated_fraction;
  summary["warnings"] = result.warnings;
}

void writeFitSeries(const ident::IdentificationResult& result, const std::string& path, const std::string& measured_name) {
  io::TimeSeries figure;
  figure.source = path;
  figure.add("t", result.t);
  figure.add(measured_name, result.force_measured);
  figure.add("F_model", result.force_model);
  io::writeTimeSeries(figure, path);
}

}  // namespace lpvfe::workflow
