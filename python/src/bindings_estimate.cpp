// Estimation in Python: a log's columns as numpy arrays run through the CLI's own streaming estimate
// (workflow::estimateRows over sim/streaming_estimate.h, so alpha_hat is the CLI's bit for bit), a log
// file through workflow::estimate (the CLI's call), and the stateful Estimator for samples that arrive one
// at a time (the estimator, alarm and verdict the streaming estimate runs per row, without the log checks).
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "bindings.h"
#include "lpvfe/error.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/io/row_sink.h"
#include "lpvfe/io/row_source.h"
#include "lpvfe/workflow/estimate.h"

namespace lpvfe::python {
namespace {

using Column = py::array_t<double, py::array::c_style | py::array::forcecast>;

workflow::EstimateOptions estimateOptions(const std::vector<std::string>& estimators, const std::vector<std::string>& maps,
                                          const std::vector<std::string>& scales, const std::string& corner,
                                          const std::string& full_vehicle, double alarm_threshold, double alarm_persistence) {
  workflow::EstimateOptions options;
  options.estimators = estimators;
  options.maps = maps;
  options.scales = scales;
  if (!corner.empty() && corner != "fl" && corner != "fr" && corner != "rl" && corner != "rr") {
    throw InputError("--corner: " + corner + " not in {fl, fr, rl, rr}");
  }
  if (!corner.empty() && !full_vehicle.empty()) throw InputError("--corner excludes --full-vehicle");
  options.corner = corner;
  options.full_vehicle = full_vehicle;
  options.alarm_threshold = alarm_threshold;
  options.alarm_persistence = alarm_persistence;
  return options;
}

py::tuple estimateArrays(const py::object& gains_argument, const std::vector<std::string>& names, const std::vector<Column>& columns,
                         const std::string& source, const std::vector<std::string>& estimators,
                         const std::vector<std::string>& maps, const std::vector<std::string>& scales, const std::string& corner,
                         const std::string& full_vehicle, double alarm_threshold, double alarm_persistence, bool allow_edited,
                         const std::vector<std::string>& shifts, std::size_t fill_gaps) {
  if (names.size() != columns.size()) throw py::value_error("names and columns differ in length");
  workflow::EstimateOptions options =
      estimateOptions(estimators, maps, scales, corner, full_vehicle, alarm_threshold, alarm_persistence);
  options.shifts = shifts;
  options.fill_gaps = fill_gaps;
  std::ostringstream log;
  std::vector<std::string> warnings;
  std::string path;
  const io::GainsFile gains = gainsArgument(gains_argument, allow_edited, "estimate", log, warnings, path);
  io::TimeSeries log_series;
  log_series.source = source;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (columns[c].ndim() != 1) {
      throw InputError(source + ": column '" + names[c] + "' must be a 1-D array, not " + std::to_string(columns[c].ndim()) + "-D");
    }
    const double* data = columns[c].data();
    log_series.add(names[c], std::vector<double>(data, data + columns[c].size()));
  }
  io::TimeSeriesSink sink;
  workflow::EstimateResult result;
  {
    py::gil_scoped_release release;
    io::TimeSeriesRows rows(log_series);
    result = workflow::estimateRows(gains, rows, &sink, options, log, warnings);
  }
  return py::make_tuple(columnsToDict(sink.series), toPython(workflow::summaryJson(result, source)), log.str());
}

py::tuple estimateFile(const py::object& gains_argument, const py::object& data, const py::object& output,
                       const std::vector<std::string>& estimators, const std::vector<std::string>& maps,
                       const std::vector<std::string>& scales, const std::string& corner, const std::string& full_vehicle,
                       double alarm_threshold, double alarm_persistence, bool allow_edited, bool overwrite_input,
                       const std::vector<std::string>& shifts, std::size_t fill_gaps) {
  workflow::EstimateOptions options =
      estimateOptions(estimators, maps, scales, corner, full_vehicle, alarm_threshold, alarm_persistence);
  options.shifts = shifts;
  options.fill_gaps = fill_gaps;
  options.data = pathArgument(data);
  if (!output.is_none()) options.output = pathArgument(output);
  std::ostringstream log;
  std::vector<std::string> warnings;
  std::string gains_path;
  const io::GainsFile gains = gainsArgument(gains_argument, allow_edited, "estimate", log, warnings, gains_path);
  // As `lpvfe estimate`: `output` must not replace the log or the gains file.
  io::refuseOverwritingInputs(options.output, "-o", {{"--data", options.data}, {"--gains", gains_path}}, overwrite_input);
  workflow::EstimateResult result;
  {
    py::gil_scoped_release release;
    result = workflow::estimate(gains, options, log, warnings);
  }
  return py::make_tuple(result.output, toPython(workflow::summaryJson(result, options.data)), log.str());
}

// One estimator with its alarm and verdict, stepped per sample as the streaming estimate steps them.
class StreamingEstimator {
 public:
  StreamingEstimator(io::GainsFile gains, const std::string& name, double alarm_threshold, double alarm_persistence)
      : gains_(std::move(gains)),
        estimator_(makeOne(gains_, name)),
        verdict_(verdictFor(alarm_threshold, alarm_persistence), gains_.sample_time) {}

  double step(double z_def, double zs_ddot, double d_c, double z_def_dot) {
    estimation::SensorSample sample;
    sample.z_def = z_def;
    sample.zs_ddot = zs_ddot;
    sample.d_c = d_c;
    sample.z_def_dot = z_def_dot;
    output_ = estimator_->step(sample);
    state_ = verdict_.step(output_.alpha_hat, output_.alpha_updating);
    return output_.alpha_hat;
  }

  py::dict stepMany(const Column& z_def, const Column& zs_ddot, const Column& d_c, const std::optional<Column>& z_def_dot) {
    const py::ssize_t n = z_def.size();
    for (const Column* column : {&zs_ddot, &d_c}) {
      if (column->size() != n) throw py::value_error("step_many: z_def, zs_ddot, d_c (and z_def_dot) must have the same length");
    }
    if (z_def_dot && z_def_dot->size() != n) throw py::value_error("step_many: z_def_dot must have the length of z_def");
    py::array_t<double> alpha_hat(n), alarm_column(n), rho(n), updating(n), verdict_column(n);
    double* alpha_out = alpha_hat.mutable_data();
    double* alarm_out = alarm_column.mutable_data();
    double* rho_out = rho.mutable_data();
    double* updating_out = updating.mutable_data();
    double* verdict_out = verdict_column.mutable_data();
    const double* z = z_def.data();
    const double* a = zs_ddot.data();
    const double* d = d_c.data();
    const double* r = z_def_dot ? z_def_dot->data() : nullptr;
    {
      py::gil_scoped_release release;
      for (py::ssize_t k = 0; k < n; ++k) {
        alpha_out[k] = step(z[k], a[k], d[k], r != nullptr ? r[k] : std::numeric_limits<double>::quiet_NaN());
        alarm_out[k] = state_.alarm.active ? 1.0 : 0.0;
        rho_out[k] = output_.rho;
        updating_out[k] = output_.alpha_updating ? 1.0 : 0.0;
        verdict_out[k] = static_cast<double>(static_cast<int>(state_.verdict));
      }
    }
    py::dict out;
    out["alpha_hat"] = alpha_hat;
    out["alarm"] = alarm_column;
    out["rho"] = rho;
    out["updating"] = updating;
    out["verdict"] = verdict_column;
    return out;
  }

  void reset() {
    estimator_->reset();
    verdict_.reset();
    output_ = {};
    state_ = {};
  }

  const estimation::EstimatorOutput& output() const { return output_; }
  bool alarm() const { return state_.alarm.active; }
  std::string verdict() const { return estimation::toString(state_.verdict); }
  std::string name() const { return estimator_->name(); }
  double sampleTime() const { return gains_.sample_time; }

 private:
  static std::unique_ptr<estimation::FaultEstimator> makeOne(const io::GainsFile& gains, const std::string& name) {
    auto estimators = estimation::makeEstimators({name}, gains);
    return std::move(estimators.front());
  }
  static estimation::VerdictOptions verdictFor(double threshold, double persistence) {
    workflow::EstimateOptions options;
    options.alarm_threshold = threshold;
    options.alarm_persistence = persistence;
    return workflow::verdictOptions(options);
  }

  io::GainsFile gains_;  // the estimator may refer to it: it lives as long as the estimator
  std::unique_ptr<estimation::FaultEstimator> estimator_;
  estimation::FaultVerdict verdict_;
  estimation::EstimatorOutput output_;
  estimation::VerdictState state_;
};

}  // namespace

void registerEstimate(py::module_& module) {
  module.def("estimate_arrays", &estimateArrays, py::arg("gains"), py::arg("names"), py::arg("columns"), py::arg("source"),
             py::arg("estimators"), py::arg("maps"), py::arg("scales"), py::arg("corner"), py::arg("full_vehicle"),
             py::arg("alarm_threshold"), py::arg("alarm_persistence"), py::arg("allow_edited"), py::arg("shifts"),
             py::arg("fill_gaps"));
  module.def("estimate_file", &estimateFile, py::arg("gains"), py::arg("data"), py::arg("output"), py::arg("estimators"),
             py::arg("maps"), py::arg("scales"), py::arg("corner"), py::arg("full_vehicle"), py::arg("alarm_threshold"),
             py::arg("alarm_persistence"), py::arg("allow_edited"), py::arg("overwrite_input"), py::arg("shifts"),
             py::arg("fill_gaps"));
  module.attr("DEFAULT_ALARM_THRESHOLD") = estimation::AlarmOptions{}.threshold;
  module.attr("DEFAULT_ALARM_PERSISTENCE") = estimation::AlarmOptions{}.persistence;

  py::class_<StreamingEstimator>(module, "Estimator", R"doc(
The run-time fault estimator, one sample at a time, for samples that arrive as a stream.

Estimator(gains, estimator="lpv", alarm_threshold=DEFAULT_ALARM_THRESHOLD,
          alarm_persistence=DEFAULT_ALARM_PERSISTENCE, allow_edited=False)

gains: a Gains object or a gains file path. estimator: lpv, smo, ekf or lti. The alarm and verdict are
those of `lpvfe estimate` with the same options. step() must be called at the gains' sample_time (s).
Samples are not checked (unlike estimate(), which checks a log and holds NaN and implausible samples):
feed finite SI values. The output of step(k) is alpha_hat for sample k - delay (the centred rate estimate
delays it by a few samples, estimation/fault_estimator.h), exactly as the column alpha_hat_<estimator> of
estimate() on the same samples.
)doc")
      .def(py::init([](const py::object& gains, const std::string& estimator, double alarm_threshold, double alarm_persistence,
                       bool allow_edited) {
             std::ostringstream log;
             std::vector<std::string> warnings;
             std::string path;
             io::GainsFile file = gainsArgument(gains, allow_edited, "estimate", log, warnings, path);
             return std::make_unique<StreamingEstimator>(std::move(file), estimator, alarm_threshold, alarm_persistence);
           }),
           py::arg("gains"), py::arg("estimator") = "lpv", py::arg("alarm_threshold") = estimation::AlarmOptions{}.threshold,
           py::arg("alarm_persistence") = estimation::AlarmOptions{}.persistence, py::arg("allow_edited") = false)
      .def("step", &StreamingEstimator::step, py::arg("z_def"), py::arg("zs_ddot"), py::arg("d_c"),
           py::arg("z_def_dot") = std::numeric_limits<double>::quiet_NaN(),
           "step(z_def [m], zs_ddot [m/s^2], d_c [duty fraction], z_def_dot=nan [m/s, measured]) -> alpha_hat")
      .def("step_many", &StreamingEstimator::stepMany, py::arg("z_def"), py::arg("zs_ddot"), py::arg("d_c"),
           py::arg("z_def_dot") = py::none(),
           "step() over arrays in one call: dict of numpy arrays alpha_hat, alarm, rho, updating, verdict (codes "
           "0 not_excited, 1 healthy, 2 degraded, 3 model_mismatch), the columns estimate() writes")
      .def("reset", &StreamingEstimator::reset, "Back to the initial state (alpha_hat = 1, at rest, no alarm).")
      .def_property_readonly("alpha_hat", [](const StreamingEstimator& e) { return e.output().alpha_hat; })
      .def_property_readonly("rho", [](const StreamingEstimator& e) { return e.output().rho; }, "N: the scheduling force")
      .def_property_readonly("updating", [](const StreamingEstimator& e) { return e.output().alpha_updating; },
                             "False while alpha_hat is held (|rho| too small)")
      .def_property_readonly("outside_design_range", [](const StreamingEstimator& e) { return e.output().outside_design_range; })
      .def_property_readonly("alarm", &StreamingEstimator::alarm, "the fault alarm is raised")
      .def_property_readonly("verdict", &StreamingEstimator::verdict, "not_excited, healthy, degraded or model_mismatch")
      .def_property_readonly("name", &StreamingEstimator::name)
      .def_property_readonly("sample_time", &StreamingEstimator::sampleTime, "s");
}

}  // namespace lpvfe::python
