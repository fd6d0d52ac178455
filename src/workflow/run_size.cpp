#include "lpvfe/workflow/run_size.h"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"

namespace lpvfe::workflow {
namespace {

std::string gib(double bytes) { return numberText(bytes / (1024.0 * 1024.0 * 1024.0), 3) + " GiB"; }

}  // namespace

void refuseRunsThatDoNotFit(const sim::Scenario& scenario, const std::string& source, const std::string& output) {
  const double rows = std::floor(scenario.duration / scenario.dt) + 1.0;
  const double corners = scenario.plant == sim::PlantModel::kFullVehicle ? 4.0 : 1.0;
  const double columns = 1.0 + corners * (kColumnsPerCorner + 5.0 * static_cast<double>(scenario.estimators.size()));
  const double memory = rows * columns * 8.0;
  const double physical = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  const std::string what = source + ": duration " + numberText(scenario.duration) + " s at dt " + numberText(scenario.dt) +
                           " s is " + numberText(rows, 4) + " rows of about " + numberText(columns) + " columns";
  if (!std::isfinite(memory) || (physical > 0.0 && memory > 0.5 * physical)) {
    throw InputError(what + ": about " + gib(memory) + " in memory, more than half of this machine's " + gib(physical) +
                     "; simulate a shorter duration (or several)");
  }
  std::filesystem::path directory = std::filesystem::path(output).parent_path();
  if (directory.empty()) directory = ".";
  struct statvfs disk {};
  if (::statvfs(directory.c_str(), &disk) != 0) return;  // a bad directory is reported by the writer
  const double free_bytes = static_cast<double>(disk.f_bavail) * static_cast<double>(disk.f_frsize);
  const bool mat = std::filesystem::path(output).extension() == ".mat";
  const double file = rows * columns * (mat ? 8.0 : 24.0);
  if (file > free_bytes) {
    throw InputError(what + ": up to " + gib(file) + " for '" + output + "', but its file system has " + gib(free_bytes) +
                     " free");
  }
}

}  // namespace lpvfe::workflow
