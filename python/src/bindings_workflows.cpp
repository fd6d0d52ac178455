// The other workflows in Python, each called as its command calls it (apps/lpvfe/command_*.cpp):
// simulate a scenario, identify and calibrate a damper, generate the embedded C estimator, run a campaign.
#include <pybind11/stl.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <sstream>

#include "bindings.h"
#include "lpvfe/campaign/campaign_file.h"
#include "lpvfe/campaign/campaign_runner.h"
#include "lpvfe/codegen/observer_codegen.h"
#include "lpvfe/error.h"
#include "lpvfe/io/output_transaction.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/report/campaign_page.h"
#include "lpvfe/report/gnuplot.h"
#include "lpvfe/workflow/calibrate.h"
#include "lpvfe/workflow/design/default_design.h"
#include "lpvfe/workflow/identify.h"
#include "lpvfe/workflow/simulate.h"
#include "lpvfe/workflow/verdict_defaults.h"

namespace lpvfe::python {
namespace {

// A scenario path as is; a bare name ("paper-sim") is the first <data dir>/scenarios/<name>.toml.
std::string resolveScenario(const std::string& name_or_path) {
  const bool path = name_or_path.find('/') != std::string::npos || std::filesystem::path(name_or_path).extension() == ".toml";
  if (path || std::filesystem::exists(name_or_path)) return name_or_path;
  for (const std::string& dir : io::dataDirectories()) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / "scenarios" / (name_or_path + ".toml");
    if (std::filesystem::exists(candidate)) return candidate.string();
  }
  return name_or_path;  // loadScenario names the missing file
}

// A Gains object without a file of its own is written to a temporary file for the run (simulate reads a
// gains file, as the CLI's --gains); removed when the run ends.
struct GainsPath {
  std::string path;
  bool temporary = false;
  ~GainsPath() {
    if (temporary) {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  }
};

py::tuple simulateScenario(const py::object& scenario_argument, const py::object& gains, const py::object& output,
                           bool allow_edited, bool overwrite_input) {
  const std::string scenario_path = resolveScenario(pathArgument(scenario_argument));
  const io::Scenario scenario = io::loadScenario(scenario_path);
  workflow::SimulateOptions options;
  GainsPath gains_path;
  if (py::isinstance<Gains>(gains)) {
    const Gains& object = gains.cast<const Gains&>();
    if (!object.file.source.empty() && std::filesystem::exists(object.file.source)) {
      gains_path.path = object.file.source;
    } else {
      gains_path.path = (std::filesystem::temp_directory_path() /
                         ("lpvfe-python-simulate-" + std::to_string(reinterpret_cast<std::uintptr_t>(&object)) + ".toml"))
                            .string();
      io::writeGainsFile(object.file, gains_path.path);
      gains_path.temporary = true;
    }
  } else if (!gains.is_none()) {
    gains_path.path = pathArgument(gains);
  }
  options.gains = gains_path.path;
  options.allow_edited_gains = allow_edited;
  if (!output.is_none()) options.output = pathArgument(output);
  workflow::refuseUnsafeOutput(scenario, scenario_path, options, "output", overwrite_input);
  options.default_design = [](const workflow::DefaultDesignRequest& request) { return workflow::defaultDesign(request); };
  std::ostringstream log;
  workflow::SimulateResult result;
  {
    py::gil_scoped_release release;
    result = workflow::simulate(scenario, options, log);
  }
  return py::make_tuple(columnsToDict(result.series),
                        toPython(workflow::summaryJson(result, scenario, scenario_path, options.output)), log.str());
}

py::tuple identifyDamper(const workflow::IdentifyOptions& options) {
  std::ostringstream log;
  workflow::IdentifyResult result;
  {
    py::gil_scoped_release release;
    result = workflow::identify(options, log);
  }
  return py::make_tuple(toPython(workflow::summaryJson(result, options.data)), log.str());
}

py::tuple calibrateDamper(const workflow::CalibrateOptions& options) {
  std::ostringstream log;
  workflow::CalibrateResult result;
  {
    py::gil_scoped_release release;
    result = workflow::calibrate(options, log);
  }
  return py::make_tuple(toPython(workflow::summaryJson(result, options.data)), log.str());
}

py::tuple generateCode(const py::object& gains_argument, const py::object& out_dir, bool single, bool allow_edited) {
  std::ostringstream log;
  std::vector<std::string> warnings;
  std::string gains_path;
  const io::GainsFile gains = gainsArgument(gains_argument, allow_edited, "codegen", log, warnings, gains_path);
  const std::string output = pathArgument(out_dir);
  codegen::CodegenOptions settings;
  settings.precision = single ? codegen::Precision::kFloat : codegen::Precision::kDouble;
  settings.alarm = workflow::defaultAlarm();
  const codegen::GeneratedObserver generated = codegen::generateObserver(gains, settings);
  // The five files appear together or not at all; a directory made for them is removed on failure.
  io::OutputTransaction outputs;
  outputs.createDirectories(output);
  codegen::writeObserver(generated, output);
  outputs.commit();
  const std::filesystem::path dir(output);
  log << "codegen: wrote " << (dir / codegen::kHeaderName).string() << ", " << codegen::kSourceName << ", "
      << codegen::kConfigName << ", " << codegen::kKernelHeaderName << " and " << codegen::kKernelSourceName << " ("
      << (single ? "float" : "double") << ", " << generated.flops.total() << " flops per step, " << generated.table_bytes
      << " bytes of tables)\n";
  io::Json summary;
  summary["header"] = (dir / codegen::kHeaderName).string();
  summary["source"] = (dir / codegen::kSourceName).string();
  summary["kernel_source"] = (dir / codegen::kKernelSourceName).string();
  summary["precision"] = single ? "float" : "double";
  summary["flops_per_step"] = generated.flops.total();
  summary["math_calls_per_step"] = generated.flops.mathCalls();
  summary["table_bytes"] = generated.table_bytes;
  summary["needs_math_library"] = generated.needs_math_library;
  summary["warnings"] = warnings;
  return py::make_tuple(toPython(summary), log.str());
}

py::tuple runCampaign(const py::object& campaign_path, const py::object& out, int jobs, bool resume,
                      std::optional<long long> limit, const std::vector<long long>& only, bool page, bool progress) {
  const std::string path = pathArgument(campaign_path);
  // As `lpvfe campaign`: the whole file is checked (and every case built) before any case runs.
  const campaign::Campaign c = campaign::loadCampaign(path);
  campaign::RunOptions run;
  run.out = pathArgument(out);
  if (jobs < 0) throw InputError("--jobs " + std::to_string(jobs) + " must be >= 0 (0: the core count)");
  run.jobs = jobs;
  run.resume = resume;
  run.progress = progress;
  if (limit) {
    if (*limit < 0) throw InputError("--limit " + std::to_string(*limit) + " must be >= 0");
    run.limit = static_cast<std::size_t>(*limit);
  }
  for (const long long index : only) {
    if (index < 0) throw InputError("--only: '" + std::to_string(index) + "' is not a case index");
    run.only.push_back(static_cast<std::size_t>(index));
  }
  run.command = "lpvfe campaign " + path;
  std::ostringstream log;
  io::Json summary;
  {
    py::gil_scoped_release release;
    summary = campaign::runCampaign(c, run);
    if (page && !summary.empty()) {
      try {
        const report::CampaignPage written = report::writeCampaignPage(run.out, report::findGnuplot());
        summary["page"] = written.index;
        log << "campaign: wrote " << written.index << " (" << written.figures.size() << " figures)\n";
      } catch (const std::runtime_error& e) {  // no gnuplot, or it failed: the tables stand without the page
        log << "campaign: warning: no HTML page: " << e.what() << "\n";
      }
    }
  }
  return py::make_tuple(toPython(summary), log.str());
}

}  // namespace

void registerWorkflows(py::module_& module) {
  module.def("simulate", &simulateScenario, py::arg("scenario"), py::arg("gains"), py::arg("output"), py::arg("allow_edited"),
             py::arg("overwrite_input"));

  py::class_<workflow::IdentifyOptions>(module, "IdentifyOptions")
      .def(py::init<>())
      .def_readwrite("data", &workflow::IdentifyOptions::data)
      .def_readwrite("output", &workflow::IdentifyOptions::output)
      .def_readwrite("prior", &workflow::IdentifyOptions::prior)
      .def_readwrite("fit_csv", &workflow::IdentifyOptions::fit_csv)
      .def_readwrite("loss", &workflow::IdentifyOptions::loss)
      .def_readwrite("loss_scale", &workflow::IdentifyOptions::loss_scale)
      .def_readwrite("force_column", &workflow::IdentifyOptions::force_column)
      .def_readwrite("derivative_cutoff", &workflow::IdentifyOptions::derivative_cutoff)
      .def_readwrite("max_relative_error", &workflow::IdentifyOptions::max_relative_error)
      .def_readwrite("force_limit", &workflow::IdentifyOptions::force_limit);
  module.def("identify", &identifyDamper, py::arg("options"));

  py::class_<workflow::CalibrateOptions>(module, "CalibrateOptions")
      .def(py::init<>())
      .def_readwrite("vehicle", &workflow::CalibrateOptions::vehicle)
      .def_readwrite("data", &workflow::CalibrateOptions::data)
      .def_readwrite("output", &workflow::CalibrateOptions::output)
      .def_readwrite("fit_csv", &workflow::CalibrateOptions::fit_csv)
      .def_readwrite("maps", &workflow::CalibrateOptions::maps)
      .def_readwrite("scales", &workflow::CalibrateOptions::scales)
      .def_readwrite("shifts", &workflow::CalibrateOptions::shifts)
      .def_readwrite("loss", &workflow::CalibrateOptions::loss)
      .def_readwrite("loss_scale", &workflow::CalibrateOptions::loss_scale)
      .def_readwrite("derivative_cutoff", &workflow::CalibrateOptions::derivative_cutoff)
      .def_readwrite("max_relative_error", &workflow::CalibrateOptions::max_relative_error)
      .def_readwrite("force_limit", &workflow::CalibrateOptions::force_limit)
      .def_readwrite("rate", &workflow::CalibrateOptions::rate)
      .def_readwrite("uncertain_sign", &workflow::CalibrateOptions::uncertain_sign);
  module.def("calibrate", &calibrateDamper, py::arg("options"));

  module.def("codegen", &generateCode, py::arg("gains"), py::arg("out_dir"), py::arg("single"), py::arg("allow_edited"));
  module.def("run_campaign", &runCampaign, py::arg("campaign"), py::arg("out"), py::arg("jobs"), py::arg("resume"),
             py::arg("limit"), py::arg("only"), py::arg("page"), py::arg("progress"));
}

}  // namespace lpvfe::python
