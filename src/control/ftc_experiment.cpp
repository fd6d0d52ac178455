// Healthy / faulty / fault-tolerant comparison rows. See ftc_experiment.h.
#include "lpvfe/control/ftc_experiment.h"

#include "lpvfe/control/full_vehicle_closed_loop.h"

#include <cmath>
#include <stdexcept>
#include <utility>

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

// The healthy, faulty (one damper at `base`'s fault, uncompensated) and fault-tolerant runs of one case,
// with their per-sample traces when `record`: the one place both the table and the figure run them.
FtcTraces runHealthyFaultyTolerant(const ClosedLoopSpec& base, const io::GainsFile& gains, bool record, const char* caller) {
  if (base.scenario.fault.kind == vehicle::FaultSpec::Kind::kNone) {
    throw std::invalid_argument(std::string(caller) + ": the base spec has no fault to compare with");
  }
  FtcTraces runs;
  ClosedLoopSpec spec = base;
  spec.record = record;
  spec.controller.fault_tolerant = false;
  runs.faulty = runClosedLoop(spec, gains);
  spec.controller.fault_tolerant = true;
  runs.tolerant = runClosedLoop(spec, gains);
  spec.controller.fault_tolerant = false;
  spec.scenario.fault = vehicle::FaultSpec{};
  runs.healthy = runClosedLoop(spec, gains);
  return runs;
}

}  // namespace

FtcRow runFtcComparison(const std::string& road, const ClosedLoopSpec& base, const io::GainsFile& gains) {
  FtcTraces runs = runHealthyFaultyTolerant(base, gains, false, "runFtcComparison");
  FtcRow row;
  row.road = road;
  row.controller = toString(base.controller.law);
  row.healthy = std::move(runs.healthy);
  row.faulty = std::move(runs.faulty);
  row.tolerant = std::move(runs.tolerant);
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

std::vector<FtcRoad> ftcRoads() {
  std::vector<FtcRoad> roads;
  vehicle::RoadSpec bench;  // scenarios/paper-bench.toml's road
  bench.kind = vehicle::RoadSpec::Kind::kSine;
  bench.amplitude = 0.002;
  bench.frequency = 8.0;
  roads.push_back({"bench", bench});
  constexpr double kScale = 5.0;  // the Soben-car is a 1/5 model
  for (const auto& [label, full_speed_kmh] : {std::pair<const char*, double>{"iso-c-30kmh", 30.0},
                                              std::pair<const char*, double>{"iso-c-60kmh", 60.0}}) {
    vehicle::RoadSpec iso;
    iso.kind = vehicle::RoadSpec::Kind::kIso8608;
    iso.iso_class = 'C';
    iso.speed = full_speed_kmh / 3.6 / std::sqrt(kScale);
    iso.iso_geometric_scale = 1.0 / kScale;
    iso.iso_n_min = 0.011 * kScale;
    iso.iso_n_max = 2.83 * kScale;
    iso.seed = 7;
    roads.push_back({label, iso});
  }
  return roads;
}

std::vector<ControlLaw> ftcLaws() {
  return {ControlLaw::kSkyhook, ControlLaw::kGroundhook, ControlLaw::kHybrid, ControlLaw::kSkyhookAdd};
}

namespace {

// The experiment's scenario for either plant: the road, the gains' sample time, the damper at 50 % from
// t = 0 (a step at the start), the metrics over the last 2 s.
sim::Scenario ftcScenario(const FtcRoad& road, sim::PlantModel plant, const std::string& vehicle_file,
                          const io::GainsFile& gains, double duration) {
  sim::Scenario s;
  s.source = "ftc experiment (" + road.label + (plant == sim::PlantModel::kFullVehicle ? ", full vehicle)" : ")");
  s.duration = duration;
  s.dt = gains.sample_time;
  s.vehicle = vehicle_file;
  s.plant = plant;
  s.road = road.road;
  s.fault.kind = vehicle::FaultSpec::Kind::kStep;
  s.fault.t_start = 0.0;
  s.fault.alpha_end = 0.5;
  s.metrics_window = {duration - 2.0, duration};
  return s;
}

// A full-vehicle run seen as one row's run: the body's comfort, the weak corner's road holding and travel.
ClosedLoopResult asRowRun(const FullVehicleClosedLoopResult& run, std::size_t weak) {
  ClosedLoopResult r;
  r.metrics = run.corners[weak];
  r.metrics.wk_rms = run.body.wk_rms;
  r.metrics.vdv = run.body.vdv;
  r.metrics.body_rms = run.body.heave_rms;
  r.alpha_hat_end = run.alpha_hat_end[weak];
  r.tolerant_share = run.allocated_share;
  r.max_abs_state = run.max_abs_state;
  r.finite = run.finite;
  return r;
}

FtcRow fullVehicleRow(const FtcRoad& road, ControlLaw law, const std::string& full_vehicle_file, const io::GainsFile& gains,
                      double duration) {
  FullVehicleClosedLoopSpec spec;
  spec.scenario = ftcScenario(road, sim::PlantModel::kFullVehicle, full_vehicle_file, gains, duration);
  sim::Scenario& s = spec.scenario;
  s.road.speed = 14.9;  // scenarios/paper-bench.toml
  s.road.right_track_scale = 0.9;
  s.road.right_track_delay = 0.005;
  spec.controller.law = law;
  FtcRow row;
  row.road = road.label;
  row.controller = toString(law);
  // the healthy run, then the front-left damper at 50 % from the start (ftcScenario's fault, on one corner)
  const vehicle::FaultSpec fault = s.fault;
  s.fault = vehicle::FaultSpec{};
  row.healthy = asRowRun(runFullVehicleClosedLoop(spec, gains), 0);
  s.corner_faults.assign(4, vehicle::FaultSpec{});
  s.corner_faults[0] = fault;
  row.faulty = asRowRun(runFullVehicleClosedLoop(spec, gains), 0);
  spec.controller.fault_tolerant = true;
  row.tolerant = asRowRun(runFullVehicleClosedLoop(spec, gains), 0);
  row.recovered_wk = recoveredShare(row.healthy.metrics.wk_rms, row.faulty.metrics.wk_rms, row.tolerant.metrics.wk_rms);
  row.recovered_tyre = recoveredShare(row.healthy.metrics.tyre_load_ratio, row.faulty.metrics.tyre_load_ratio,
                                      row.tolerant.metrics.tyre_load_ratio);
  return row;
}

}  // namespace

std::vector<FtcRow> runFtcExperiment(const std::string& vehicle_file, const io::GainsFile& gains, double duration,
                                     const std::string& full_vehicle_file) {
  if (!(duration > 2.0)) throw std::invalid_argument("runFtcExperiment: the duration must exceed the 2 s metrics window");
  std::vector<FtcRow> rows;
  for (const FtcRoad& road : ftcRoads()) {
    for (ControlLaw law : ftcLaws()) {
      if (road.label == "bench" && !full_vehicle_file.empty()) {
        rows.push_back(fullVehicleRow(road, law, full_vehicle_file, gains, duration));
        continue;
      }
      const ClosedLoopSpec spec = ftcQuarterCarSpec(road, law, vehicle_file, gains, duration);
      rows.push_back(runFtcComparison(road.label, spec, gains));
    }
  }
  return rows;
}

ClosedLoopSpec ftcQuarterCarSpec(const FtcRoad& road, ControlLaw law, const std::string& vehicle_file,
                                 const io::GainsFile& gains, double duration) {
  ClosedLoopSpec spec;
  spec.scenario = ftcScenario(road, sim::PlantModel::kQuarterCarNonlinear, vehicle_file, gains, duration);
  spec.controller.law = law;
  return spec;
}

FtcTraces runFtcTraces(const ClosedLoopSpec& base, const io::GainsFile& gains) {
  // The same three runs as runFtcComparison, recorded: the figure shows the runs the table measures.
  return runHealthyFaultyTolerant(base, gains, true, "runFtcTraces");
}

io::TimeSeries ftcTraceSeries(const FtcTraces& traces, const std::string& source, std::size_t stride) {
  if (stride == 0) throw std::invalid_argument("ftcTraceSeries: stride must be at least 1");
  const ClosedLoopTraces& h = traces.healthy.traces;
  const ClosedLoopTraces& f = traces.faulty.traces;
  const ClosedLoopTraces& t = traces.tolerant.traces;
  const std::size_t n = h.t.size();
  if (n == 0 || f.t.size() != n || t.t.size() != n) {
    throw std::invalid_argument("ftcTraceSeries: the three runs must be recorded and of one length");
  }
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < n; i += stride) rows.push_back(i);
  if (rows.back() != n - 1) rows.push_back(n - 1);  // the end of the run, where the metrics window closes
  const auto pick = [&](const std::vector<double>& values) {
    std::vector<double> out;
    out.reserve(rows.size());
    for (std::size_t i : rows) out.push_back(values[i]);
    return out;
  };
  io::TimeSeries series;
  series.source = source;
  series.add("t", pick(h.t));
  series.add("tyre_force_h", pick(h.tyre_force));
  series.add("tyre_force_f", pick(f.tyre_force));
  series.add("tyre_force_t", pick(t.tyre_force));
  series.add("zs_ddot_h", pick(h.zs_ddot));
  series.add("zs_ddot_f", pick(f.zs_ddot));
  series.add("zs_ddot_t", pick(t.zs_ddot));
  series.add("alpha_hat_f", pick(f.alpha_hat));
  series.add("alpha_hat_t", pick(t.alpha_hat));
  series.add("alpha_used_f", pick(f.alpha_used));
  series.add("alpha_used_t", pick(t.alpha_used));
  series.add("alpha", pick(f.alpha));
  return series;
}

}  // namespace lpvfe::control
