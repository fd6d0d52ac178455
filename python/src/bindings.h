#pragma once
// What the translation units of the extension module _lpvfe share (docs/python.md). The extension wraps
// the workflow layer (include/lpvfe/workflow, the campaign runner), never the CLI: a Python call runs the
// same checks and computations as the command and raises the command's message. The public, documented
// API is the pure-Python package python/lpvfe/__init__.py, which calls these functions.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/lpv/verification.h"

namespace lpvfe::python {

namespace py = pybind11;

// A gains file as Python sees it: the file's content, and, for one just designed, the design's summary
// (`lpvfe design --json`) and its dense verification report.
struct Gains {
  io::GainsFile file;
  std::string design_summary;  // JSON text; "" when loaded from a file
  std::optional<lpv::VerificationReport> verification;
};

// A JSON value as Python objects (dict, list, float, ...), through the json module: NaN is null there too.
py::object toPython(const io::Json& json);

// The columns of a series as a dict name -> 1-D float64 numpy array (copies, in column order).
py::dict columnsToDict(const io::TimeSeries& series);

// The gains a call names: a Gains object as is, or a path (str or os.PathLike) loaded the way every
// command loads one (workflow/gains_loading.h: checked, an edited file refused unless allow_edited, the
// warnings to `log` as "<command>: warning: ..." and into `warnings`). `path` gets the file's path ("" for
// a Gains object without one).
io::GainsFile gainsArgument(const py::object& gains, bool allow_edited, const std::string& command, std::ostream& log,
                            std::vector<std::string>& warnings, std::string& path);

// A str or os.PathLike as a path string (os.fspath).
std::string pathArgument(const py::object& path);

void registerGains(py::module_& module);      // bindings_gains.cpp: Gains, load_gains, design, analyze
void registerEstimate(py::module_& module);   // bindings_estimate.cpp: estimate (arrays, file), Estimator
void registerWorkflows(py::module_& module);  // bindings_workflows.cpp: simulate, identify, calibrate, codegen, campaign

}  // namespace lpvfe::python
