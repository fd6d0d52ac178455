// Healthy / faulty / fault-tolerant comparison rows. See ftc_experiment.h.
#include "lpvfe/control/ftc_experiment.h"

#include <cmath>
#include <stdexcept>

namespace lpvfe::control {
namespace {

nlohmann::json number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

nlohmann::json metricsJson(const RideMetrics& m) {
  return {{"wk_rms", number(m.wk_rms)},
          {"vdv", number(m.vdv)},
          {"body_rms", number(m.body_rms)},
          {"tyre_load_ratio", number(m.tyre_load_ratio)},
          {"travel_used", number(m.travel_used)},
          {"z_def_rms", number(m.z_def_rms)},
          {"damper_energy", number(m.damper_energy)},
          {"damper_energy_returned", number(m.damper_energy_returned)}};
}

}  // namespace

FtcRow runFtcComparison(const std::string& road, const ClosedLoopSpec& base, const io::GainsFile& gains) {
  if (base.scenario.fault.kind == vehicle::FaultSpec::Kind::kNone) {
    throw std::invalid_argument("runFtcComparison: the base spec has no fault to compare with");
  }
  FtcRow row;
  row.road = road;
  row.controller = toString(base.controller.law);
  ClosedLoopSpec spec = base;
  spec.record = false;
  spec.controller.fault_tolerant = false;
  row.faulty = runClosedLoop(spec, gains);
  spec.controller.fault_tolerant = true;
  row.tolerant = runClosedLoop(spec, gains);
  spec.controller.fault_tolerant = false;
  spec.scenario.fault = vehicle::FaultSpec{};
  row.healthy = runClosedLoop(spec, gains);
  row.recovered_wk = recoveredShare(row.healthy.metrics.wk_rms, row.faulty.metrics.wk_rms, row.tolerant.metrics.wk_rms);
  row.recovered_tyre = recoveredShare(row.healthy.metrics.tyre_load_ratio, row.faulty.metrics.tyre_load_ratio,
                                      row.tolerant.metrics.tyre_load_ratio);
  return row;
}

nlohmann::json ftcJson(const std::vector<FtcRow>& rows) {
  nlohmann::json list = nlohmann::json::array();
  for (const FtcRow& row : rows) {
    list.push_back({{"road", row.road},
                    {"controller", row.controller},
                    {"healthy", metricsJson(row.healthy.metrics)},
                    {"faulty", metricsJson(row.faulty.metrics)},
                    {"tolerant", metricsJson(row.tolerant.metrics)},
                    {"recovered_wk", number(row.recovered_wk)},
                    {"recovered_tyre", number(row.recovered_tyre)}});
  }
  return list;
}

}  // namespace lpvfe::control
