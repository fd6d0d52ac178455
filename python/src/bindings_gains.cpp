// Gains files in Python: the Gains object (the file's fields, its matrices as numpy arrays, its
// verification), loading one, designing one (workflow/design/design.h) and analyzing one
// (workflow/design/analyze.h).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <stdexcept>

#include "bindings.h"
#include "lpvfe/error.h"
#include "lpvfe/workflow/design/analyze.h"
#include "lpvfe/workflow/design/design.h"
#include "lpvfe/workflow/gains_loading.h"

namespace lpvfe::python {
namespace {

// Matrices of the same shape stacked along a first axis: (count, rows, cols), float64.
py::array_t<double> stacked(const std::vector<Eigen::MatrixXd>& matrices) {
  const py::ssize_t count = static_cast<py::ssize_t>(matrices.size());
  const py::ssize_t rows = matrices.empty() ? 0 : matrices.front().rows();
  const py::ssize_t cols = matrices.empty() ? 0 : matrices.front().cols();
  py::array_t<double> out({count, rows, cols});
  auto view = out.mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < count; ++k) {
    for (py::ssize_t i = 0; i < rows; ++i) {
      for (py::ssize_t j = 0; j < cols; ++j) view(k, i, j) = matrices[static_cast<std::size_t>(k)](i, j);
    }
  }
  return out;
}

py::array_t<double> vectorArray(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

// The dense verification as columns (the rows of `lpvfe analyze`'s verification.csv).
py::dict verificationTable(const lpv::VerificationReport& report) {
  const std::size_t n = report.points.size();
  std::vector<double> rho(n), abscissa(n), h2(n), hinf(n);
  py::array_t<bool> in_scope(static_cast<py::ssize_t>(n)), frozen(static_cast<py::ssize_t>(n)),
      unobservable(static_cast<py::ssize_t>(n)), ok(static_cast<py::ssize_t>(n));
  auto scope_view = in_scope.mutable_unchecked<1>();
  auto frozen_view = frozen.mutable_unchecked<1>();
  auto unobservable_view = unobservable.mutable_unchecked<1>();
  auto ok_view = ok.mutable_unchecked<1>();
  for (std::size_t i = 0; i < n; ++i) {
    const lpv::FrozenRhoCheck& p = report.points[i];
    const auto k = static_cast<py::ssize_t>(i);
    rho[i] = p.rho;
    abscissa[i] = p.spectral_abscissa;
    h2[i] = p.h2;
    hinf[i] = p.hinf;
    scope_view(k) = p.in_scope;
    frozen_view(k) = p.alpha_frozen;
    unobservable_view(k) = p.alpha_unobservable;
    ok_view(k) = p.ok();
  }
  py::dict table;
  table["rho"] = vectorArray(rho);
  table["in_scope"] = in_scope;
  table["alpha_frozen"] = frozen;
  table["alpha_unobservable"] = unobservable;
  table["spectral_abscissa"] = vectorArray(abscissa);
  table["h2"] = vectorArray(h2);
  table["hinf"] = vectorArray(hinf);
  table["ok"] = ok;
  return table;
}

py::dict verificationDict(const Gains& gains) {
  py::dict verification;
  verification["points"] = gains.file.verification_points;
  verification["failures_in_scope"] = gains.file.verification_failures_in_scope;
  verification["failures_out_of_scope"] = gains.file.verification_failures_out_of_scope;
  verification["worst_abscissa"] = gains.file.verification_worst_abscissa;
  verification["guarantee"] = gains.file.guarantee;
  if (gains.verification) verification["table"] = verificationTable(*gains.verification);
  return verification;
}

// A path for the design's gains file when the caller names none: the Gains object is always what a file
// reads back as, so a Python run and the CLI on the written file use the same numbers.
std::string temporaryGainsPath() {
  std::random_device seed;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  for (;;) {
    std::ostringstream name;
    name << "lpvfe-python-gains-" << std::hex << seed() << seed() << ".toml";
    const std::filesystem::path path = dir / name.str();
    if (!std::filesystem::exists(path)) return path.string();
  }
}

py::tuple designGains(const py::object& vehicle, const py::object& config, const py::object& output, const std::string& export_sdp) {
  workflow::DesignOptions options;
  if (!vehicle.is_none()) options.vehicle = pathArgument(vehicle);
  if (!config.is_none()) options.config = pathArgument(config);
  options.export_sdp = export_sdp;
  const bool temporary = output.is_none();
  options.output = temporary ? temporaryGainsPath() : pathArgument(output);
  std::ostringstream log;
  workflow::DesignResult result;
  Gains gains;
  {
    py::gil_scoped_release release;
    result = workflow::design(options, log);
    if (result.ok()) {
      try {
        gains.file = io::readGainsFile(options.output);
      } catch (...) {
        if (temporary) std::filesystem::remove(options.output);
        throw;
      }
      if (temporary) std::filesystem::remove(options.output);
    }
  }
  if (!result.ok()) {
    // `lpvfe design` exits 1 here: the computation failed, the input was not wrong.
    throw std::runtime_error("the design does not hold, nothing was written:\n" + log.str());
  }
  if (temporary) gains.file.source = "";
  gains.design_summary = workflow::summaryJson(result, temporary ? std::string() : options.output).dump();
  gains.verification = result.report;
  return py::make_tuple(std::move(gains), log.str());
}

py::tuple analyzeGains(const py::object& gains_argument, const py::object& out, int points, double rate_bound, int pareto,
                       bool allow_edited) {
  workflow::AnalyzeOptions options;
  options.out = pathArgument(out);
  options.points = points;
  options.rate_bound = rate_bound;
  options.pareto_points = pareto;
  workflow::checkAnalyzeOptions(options);
  std::ostringstream log;
  std::vector<std::string> warnings;
  std::string path;
  const io::GainsFile gains = gainsArgument(gains_argument, allow_edited, "analyze", log, warnings, path);
  workflow::AnalyzeResult result;
  {
    py::gil_scoped_release release;
    result = workflow::analyze(gains, options);
  }
  workflow::printAnalysis(result, gains, path, options, log);
  py::dict analysis;
  analysis["summary"] = toPython(workflow::summaryJson(result, gains, path, options));
  analysis["verification"] = verificationTable(result.report);
  analysis["figure_rhos"] = vectorArray(result.figure_rhos);
  for (const auto& [key, file, curves] :
       {std::tuple{"road_error", "sigma_road_error.csv", &result.road_curves}, std::tuple{"noise", "sigma_noise.csv", &result.noise_curves}}) {
    py::list list;
    for (const lpv::SigmaCurve& curve : *curves) {
      py::dict entry;
      entry["rho"] = curve.rho;
      entry["status"] = curve.status;
      entry["peak"] = curve.peak;
      entry["sigma"] = vectorArray(curve.sigma);
      list.append(entry);
    }
    analysis[key] = list;
    // The frequency grid of the curves is the first column of their CSV.
    const std::filesystem::path csv = std::filesystem::path(options.out) / file;
    if (std::filesystem::exists(csv)) {
      const io::TimeSeries table = io::readTimeSeries(csv.string());
      if (!table.columns.empty()) analysis[(std::string("omega_") + key).c_str()] = vectorArray(table.columns.front());
    }
  }
  analysis["guarantee_holds"] = result.guaranteeHolds();
  return py::make_tuple(analysis, log.str());
}

}  // namespace

void registerGains(py::module_& module) {
  module.attr("DEFAULT_VERIFICATION_POINTS") = lpv::kDefaultVerificationPoints;
  py::class_<Gains>(module, "Gains", "An LPV observer's gains file (io/gains_file.h); see lpvfe.load_gains and lpvfe.design.")
      .def_property_readonly("source", [](const Gains& g) { return g.file.source; }, "the file read ('' if none)")
      .def_property_readonly("digest", [](const Gains& g) { return g.file.digest; })
      .def_property_readonly("load_warnings", [](const Gains& g) { return g.file.load_warnings; })
      .def_property_readonly("software_version", [](const Gains& g) { return g.file.software_version; })
      .def_property_readonly("created", [](const Gains& g) { return g.file.created; })
      .def_property_readonly("vehicle_file", [](const Gains& g) { return g.file.vehicle_file; })
      .def_property_readonly("road_model", [](const Gains& g) { return std::string(io::toName(g.file.road_model)); }, "'sine' or 'first-order'")
      .def_property_readonly("road_parameter", [](const Gains& g) { return g.file.road_parameter; }, "rad/s")
      .def_property_readonly("scheduling", [](const Gains& g) { return std::string(io::toName(g.file.scheduling)); }, "'banded' or 'paper-vertex'")
      .def_property_readonly("objective", [](const Gains& g) { return std::string(io::toName(g.file.objective)); })
      .def_property_readonly("rho_max", [](const Gains& g) { return g.file.rho_max; }, "N")
      .def_property_readonly("rho_eps", [](const Gains& g) { return g.file.rho_eps; }, "N")
      .def_property_readonly("decay_rate", [](const Gains& g) { return g.file.decay_rate; }, "1/s")
      .def_property_readonly("max_pole_magnitude", [](const Gains& g) { return g.file.max_pole_magnitude; }, "rad/s")
      .def_property_readonly("trace_n", [](const Gains& g) { return g.file.trace_n; }, "||T_{e_alpha nu}||_2^2 bound")
      .def_property_readonly("gamma_inf", [](const Gains& g) { return g.file.gamma_inf; }, "||T_{e_alpha dw}||_inf bound, 1/m")
      .def_property_readonly("certified_h2", [](const Gains& g) { return g.file.certified_h2; },
                             "the delivered gains' own ||T_{e_alpha nu}||_2 bound (a norm; inf: not certified)")
      .def_property_readonly("certified_hinf", [](const Gains& g) { return g.file.certified_hinf; },
                             "the delivered gains' own ||T_{e_alpha dw}||_inf bound, 1/m (inf: not certified)")
      .def_property_readonly("solver_status", [](const Gains& g) { return g.file.solver_status; })
      .def_property_readonly("guarantee", [](const Gains& g) { return g.file.guarantee; })
      .def_property_readonly("sample_time", [](const Gains& g) { return g.file.sample_time; }, "s")
      .def_property_readonly("states", [](const Gains& g) { return g.file.states(); })
      .def_property_readonly("alpha_index", [](const Gains& g) { return g.file.alpha_index; })
      .def_property_readonly("interpolation_error", [](const Gains& g) { return g.file.interpolation_error; })
      .def_property_readonly("A0", [](const Gains& g) { return g.file.A0; })
      .def_property_readonly("A1", [](const Gains& g) { return g.file.A1; })
      .def_property_readonly("C0", [](const Gains& g) { return g.file.C0; })
      .def_property_readonly("C1", [](const Gains& g) { return g.file.C1; })
      .def_property_readonly("B_w", [](const Gains& g) { return g.file.B_w; })
      .def_property_readonly("B_nu", [](const Gains& g) { return g.file.B_nu; })
      .def_property_readonly("D_nu", [](const Gains& g) { return g.file.D_nu; })
      .def_property_readonly("vertex_rho", [](const Gains& g) { return vectorArray(g.file.vertex_rho); }, "N, (vertices,)")
      .def_property_readonly("vertex_gain", [](const Gains& g) { return stacked(g.file.vertex_gain); }, "L per vertex, (vertices, n, 2)")
      .def_property_readonly("rho_grid", [](const Gains& g) { return vectorArray(g.file.rho_grid); }, "N, (grid,)")
      .def_property_readonly("phi", [](const Gains& g) { return stacked(g.file.phi); }, "(grid, n, n)")
      .def_property_readonly("gamma", [](const Gains& g) { return stacked(g.file.gamma); }, "(grid, n, 3)")
      .def_property_readonly("gamma_ramp", [](const Gains& g) { return stacked(g.file.gamma_ramp); }, "(grid, n, 3)")
      .def_property_readonly("verification", &verificationDict,
                             "points, failures_in_scope, failures_out_of_scope, worst_abscissa, guarantee; "
                             "'table' (numpy columns per frozen rho) for a design made in this session")
      .def_property_readonly("design_summary",
                             [](const Gains& g) { return g.design_summary.empty() ? py::object(py::none()) : toPython(io::Json::parse(g.design_summary)); },
                             "the summary of `lpvfe design --json` for a design made in this session, else None")
      .def(
          "to_toml",
          [](const Gains& g, const py::object& path) {
            const std::string file = pathArgument(path);
            io::writeGainsFile(g.file, file);
          },
          py::arg("path"), "Writes the gains file (TOML, atomically, with its digest), as lpvfe design does.")
      .def("__repr__", [](const Gains& g) {
        std::ostringstream text;
        text << "<lpvfe.Gains " << io::toName(g.file.scheduling) << ", " << g.file.states() << " states, rho_max " << g.file.rho_max
             << " N, dt " << g.file.sample_time << " s" << (g.file.source.empty() ? std::string() : ", " + g.file.source) << ">";
        return text.str();
      });

  module.def(
      "load_gains",
      [](const py::object& path, bool allow_edited) {
        std::ostringstream log;
        Gains gains;
        gains.file = workflow::loadGains(pathArgument(path), allow_edited, "load_gains", log);
        return py::make_tuple(std::move(gains), log.str());
      },
      py::arg("path"), py::arg("allow_edited") = false);
  module.def("design", &designGains, py::arg("vehicle"), py::arg("config"), py::arg("output"), py::arg("export_sdp") = "");
  module.def("analyze", &analyzeGains, py::arg("gains"), py::arg("out"), py::arg("points"), py::arg("rate_bound") = 0.0,
             py::arg("pareto") = 0, py::arg("allow_edited") = false);
}

}  // namespace lpvfe::python
