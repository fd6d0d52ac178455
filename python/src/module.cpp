// The extension module _lpvfe: the error mapping (the CLI's exit codes as Python exceptions), where the
// built-in data is found, and the helpers every binding uses.
#include <pybind11/stl.h>

#include <exception>
#include <sstream>
#include <stdexcept>

#include "bindings.h"
#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/version.h"
#include "lpvfe/workflow/gains_loading.h"

namespace lpvfe::python {

py::object toPython(const io::Json& json) { return py::module_::import("json").attr("loads")(json.dump()); }

py::dict columnsToDict(const io::TimeSeries& series) {
  py::dict columns;
  for (std::size_t c = 0; c < series.names.size(); ++c) {
    const std::vector<double>& values = series.columns[c];
    columns[py::str(series.names[c])] = py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
  }
  return columns;
}

std::string pathArgument(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

io::GainsFile gainsArgument(const py::object& gains, bool allow_edited, const std::string& command, std::ostream& log,
                            std::vector<std::string>& warnings, std::string& path) {
  if (py::isinstance<Gains>(gains)) {
    const Gains& object = gains.cast<const Gains&>();
    path = object.file.source;
    warnings.insert(warnings.end(), object.file.load_warnings.begin(), object.file.load_warnings.end());
    return object.file;
  }
  path = pathArgument(gains);
  return workflow::loadGains(path, allow_edited, command, log, &warnings);
}

namespace {

// InputError is the user's input (the CLI's exit 2): ValueError with the CLI's message. Any other failure
// of the computation (exit 1): RuntimeError. pybind11's own exceptions pass on to its translators.
void translateErrors(std::exception_ptr error) {
  try {
    if (error) std::rethrow_exception(error);
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const InputError& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
  }
}

}  // namespace

}  // namespace lpvfe::python

PYBIND11_MODULE(_lpvfe, module) {
  namespace py = pybind11;
  using namespace lpvfe::python;
  module.doc() = "lpvfe's compiled core; use the package lpvfe (docs/python.md)";
  module.attr("__version__") = lpvfe::kVersion;
  py::register_exception_translator(&translateErrors);

  module.def("set_data_dir", [](const py::object& directory) { lpvfe::io::setDataDirectory(pathArgument(directory)); },
             py::arg("directory"),
             "Default directory of the built-in vehicles, designs and scenarios ($LPVFE_DATA_DIR comes first).");
  module.def("data_dirs", &lpvfe::io::dataDirectories, "The directories searched for built-in data, in order.");
  module.def(
      "read_log",
      [](const py::object& path) {
        const std::string file = pathArgument(path);
        lpvfe::io::TimeSeries series;
        {
          py::gil_scoped_release release;
          series = lpvfe::io::readTimeSeries(file);
        }
        return columnsToDict(series);
      },
      py::arg("path"));

  registerGains(module);
  registerEstimate(module);
  registerWorkflows(module);
}
