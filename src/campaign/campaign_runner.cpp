#include "lpvfe/campaign/campaign_runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>

#include "campaign/design_exchange.h"
#include "campaign/mpi_execution.h"
#include "campaign/plant_prefetch.h"
#include "lpvfe/error.h"
#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/data_directory.h"
#include "lpvfe/lpv/default_design.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/stress/stress_case.h"

namespace lpvfe::campaign {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The shortest decimal text that reads back as the same double; "" for NaN (an empty CSV cell).
std::string shortest(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return FactorValue{false, value, {}}.toString();
}

// JSON has no NaN or infinity: they are stored as null and read back as NaN.
io::Json number(double value) { return std::isfinite(value) ? io::Json(value) : io::Json(nullptr); }
double number(const io::Json& j) { return j.is_null() ? kNaN : j.get<double>(); }

std::string keyText(double value) {
  std::ostringstream out;
  out << std::hexfloat << value;
  return out.str();
}

std::string recordPath(const std::string& out, std::size_t index) {
  std::ostringstream name;
  name << std::setw(6) << std::setfill('0') << index << ".json";
  return (fs::path(out) / "cases" / name.str()).string();
}

// The alarm statistics of one estimator at every threshold, from its alpha_hat and updating columns: the
// fault alarm of `verdict` (estimation/fault_alarm.h) with only the threshold changed, counted as
// sim/metrics.h counts them. The alarm's excitation gate does not depend on the threshold, so it is
// evaluated once per sample for all thresholds (running one FaultAlarm per threshold cost a sixth of a
// case); the per-threshold rules below are FaultAlarm::step's, and the tests check the counts against a
// rerun with the alarm itself at each threshold.
std::vector<ThresholdStatistics> sweepThresholds(const io::TimeSeries& run, const std::string& estimator, double onset,
                                                 const std::vector<double>& thresholds, const estimation::VerdictOptions& verdict,
                                                 double dt) {
  const auto& t = run.column("t");
  const auto& alpha_hat = run.column("alpha_hat_" + estimator);
  const auto& updating = run.column("updating_" + estimator);
  const estimation::AlarmOptions& a = verdict.alarm;
  for (const double threshold : thresholds) {
    estimation::AlarmOptions options = a;
    options.threshold = threshold;
    estimation::FaultAlarm check(options, dt);  // refuses the same options the alarm would
  }
  const std::size_t window = static_cast<std::size_t>(std::ceil(a.excitation_window / dt));
  const int persistence = static_cast<int>(std::ceil(a.persistence / dt));
  std::vector<unsigned char> excited(window, 0);
  std::size_t next = 0, filled = 0, excited_count = 0;
  struct Counter {
    int above = 0, below = 0;
    bool active = false;
  };
  std::vector<Counter> counters(thresholds.size());
  std::vector<ThresholdStatistics> out(thresholds.size());
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    out[i].threshold = thresholds[i];
    out[i].detect_delay = kNaN;
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (filled == window) excited_count -= excited[next];
    else ++filled;
    excited[next] = updating[k] > 0.5 ? 1 : 0;
    excited_count += excited[next];
    next = (next + 1) % window;
    const bool gate = filled == window && static_cast<double>(excited_count) >= a.min_excited_fraction * static_cast<double>(filled);
    const double loss = 1.0 - alpha_hat[k];
    for (std::size_t i = 0; i < thresholds.size(); ++i) {
      Counter& c = counters[i];
      if (gate) {  // a closed gate holds the counters and the alarm's state
        c.above = loss > thresholds[i] ? c.above + 1 : 0;
        c.below = loss < thresholds[i] - a.hysteresis ? c.below + 1 : 0;
        if (!c.active && c.above >= persistence) {
          c.active = true;
          if (t[k] < onset) ++out[i].false_alarms;
        } else if (c.active && c.below >= persistence) {
          c.active = false;
        }
      }
      // Detection as sim/metrics.h counts it: the alarm up at or after the onset, rising or not.
      if (c.active && t[k] >= onset && std::isnan(out[i].detect_delay)) out[i].detect_delay = t[k] - onset;
    }
  }
  return out;
}

io::Json factorsJson(const CampaignCase& k) {
  io::Json factors = io::Json::object();
  for (const auto& [name, value] : k.factors) {
    if (value.is_text) factors[name] = value.text;
    else factors[name] = value.number;
  }
  return factors;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
struct DesignCache::Entry {
  std::mutex mutex;
  std::condition_variable ready_signal;
  bool ready = false;
  std::optional<io::GainsFile> gains;
  std::string error;
};

io::GainsFile DesignCache::get(const vehicle::VehicleParameters& vehicle, const std::string& vehicle_file, const lpv::RoadModel& road,
                               double sample_time, const lpv::SynthesisSettings& s) {
  // Everything the design depends on, exactly (hex floats): the vehicle file, the damper it was given (a
  // calibrated one differs from the file's), the road model, the sample time and the synthesis settings.
  std::ostringstream key;
  const vehicle::DamperParameters& d = vehicle.damper;
  key << vehicle_file << '|' << vehicle.name;
  for (const double v : {d.k_nom, d.c_nom, d.tau, d.beta1, d.beta2, d.force_max, d.smooth_sign_velocity}) key << '|' << keyText(v);
  key << '|' << io::toName(road.kind);
  for (Eigen::Index i = 0; i < road.A_mw.size(); ++i) key << '|' << keyText(road.A_mw.data()[i]);
  for (Eigen::Index i = 0; i < road.height.size(); ++i) key << '|' << keyText(road.height.data()[i]);
  key << '|' << keyText(sample_time) << '|' << static_cast<int>(s.scheduling) << '|' << static_cast<int>(s.objective);
  for (const double v : {s.rho_max, s.rho_eps, s.decay_rate, s.max_pole_magnitude, s.gamma_inf, s.gamma_inf_factor, s.theta, s.force_reference}) {
    key << '|' << keyText(v);
  }
  const std::string name = key.str();
  std::shared_ptr<Entry> entry;
  bool mine = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = entries_[name];
    if (!slot) {
      slot = std::make_shared<Entry>();
      mine = true;
    }
    entry = slot;
  }
  if (mine) {
    std::optional<io::GainsFile> gains;
    std::string error;
    // Whatever fails here (the design, the text from another rank, MPI itself) becomes the entry's error:
    // the entry is always made ready, so no other case waits for it forever.
    try {
      std::optional<detail::SharedDesign> shared;
      if (exchange_) shared = exchange_->fetch(name);
      if (shared) {
        if (shared->error.empty()) gains = io::parseGainsText(shared->gains_text, "the design of " + vehicle_file + " from another MPI rank");
        else error = shared->error;
      } else {
        try {
          gains = lpv::defaultGains(vehicle, vehicle_file, road, sample_time, s, verification_threads_);
        } catch (const std::exception& e) {
          error = e.what();
        }
        if (exchange_) exchange_->publish(name, gains ? detail::SharedDesign{io::gainsFileText(*gains), ""} : detail::SharedDesign{"", error});
      }
    } catch (const std::exception& e) {
      if (!gains) error = e.what();
    }
    std::lock_guard<std::mutex> lock(entry->mutex);
    entry->gains = std::move(gains);
    entry->error = error;
    entry->ready = true;
    entry->ready_signal.notify_all();
  }
  std::unique_lock<std::mutex> lock(entry->mutex);
  while (!entry->ready && idle_work_) {
    lock.unlock();
    const bool did = idle_work_();
    lock.lock();
    if (!did) break;
  }
  entry->ready_signal.wait(lock, [&] { return entry->ready; });
  if (!entry->gains) throw std::runtime_error(entry->error);  // every case of a failed design fails alike
  return *entry->gains;
}

std::size_t DesignCache::designs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

// ---------------------------------------------------------------------------------------------------------
namespace {

// runCase with the plant run taken from `plants` when an idle worker simulated it ahead (null: none).
io::Json runCaseWith(const Campaign& c, const CampaignCase& k, DesignCache& designs, const estimation::VerdictOptions& verdict,
                     detail::PlantPrefetch* plants) {
  stress::StressOptions options;
  if (plants) {
    options.simulate = [plants, &k](const sim::Scenario& drive) {
      if (std::optional<io::TimeSeries> run = plants->take(k.index)) return std::move(*run);
      return sim::simulatePlant(drive);
    };
  }
  options.calibrate = c.calibrate;
  options.verdict = verdict;
  options.design = [&designs](const vehicle::VehicleParameters& v, const std::string& file, const lpv::RoadModel& road, double dt,
                              const lpv::SynthesisSettings& s) { return designs.get(v, file, road, dt, s); };
  std::map<std::string, std::vector<ThresholdStatistics>> sweeps;
  double healthy_seconds = 0.0;
  options.inspect = [&](const io::TimeSeries& run, const std::string& estimator, const stress::StressCaseResultView& view) {
    sweeps[estimator] = sweepThresholds(run, estimator, view.onset, c.roc_thresholds, verdict, k.spec.drive.dt);
    healthy_seconds = std::min(view.onset, view.duration);
  };
  const stress::StressCaseResult r = stress::runStressCase(k.spec, c.estimators, options);

  io::Json j;
  j["campaign"] = c.fingerprint;
  j["case"] = k.index;
  j["name"] = k.name;
  j["base"] = io::dataFileLabel(k.base);  // a shipped scenario by its built-in name, not this machine's path
  j["factors"] = factorsJson(k);
  j["error"] = r.error;
  if (r.error.empty()) {
    j["faulty"] = r.faulty;
    j["onset"] = number(r.onset);
    j["loss"] = 1.0 - r.smallest_alpha;
    j["detectable_onset"] = number(r.detectable_onset);
    j["healthy_seconds"] = healthy_seconds;
    j["decay_rate"] = r.decay_rate;
    j["calibration_fit_percent"] = number(r.calibration_fit_percent);
    j["design_damper"] = {{"k_nom", r.damper.k_nom}, {"c_nom", r.damper.c_nom}, {"tau", r.damper.tau},
                          {"beta1", r.damper.beta1}, {"beta2", r.damper.beta2}, {"force_max", number(r.damper.force_max)}};
    io::Json estimators = io::Json::array();
    for (const stress::EstimatorOutcome& o : r.outcomes) {
      io::Json e;
      e["estimator"] = o.estimator;
      e["rmse"] = number(o.metrics.rmse);
      e["bias_end"] = number(o.metrics.bias_end);
      e["settle_time"] = number(o.metrics.settle_time);
      e["detect_delay"] = number(o.metrics.detect_delay);
      e["false_alarms"] = o.metrics.false_alarms;
      e["verdict"] = estimation::toString(o.verdicts.final_verdict);
      e["excitation"] = o.verdicts.excitation;
      e["outside_design_range"] = o.verdicts.outside_design_range;
      io::Json fractions = io::Json::array();
      for (const double f : o.verdicts.fraction) fractions.push_back(f);
      e["verdict_fractions"] = fractions;
      io::Json thresholds = io::Json::array(), delays = io::Json::array(), alarms = io::Json::array();
      for (const ThresholdStatistics& s : sweeps[o.estimator]) {
        thresholds.push_back(s.threshold);
        delays.push_back(number(s.detect_delay));
        alarms.push_back(s.false_alarms);
      }
      e["sweep"] = {{"threshold", thresholds}, {"detect_delay", delays}, {"false_alarms", alarms}};
      estimators.push_back(e);
    }
    j["estimators"] = estimators;
  }
  j["wall_seconds"] = r.wall_seconds;  // the only field that differs between runs
  return j;
}

}  // namespace

io::Json runCase(const Campaign& c, const CampaignCase& k, DesignCache& designs, const estimation::VerdictOptions& verdict) {
  return runCaseWith(c, k, designs, verdict, nullptr);
}

// ---------------------------------------------------------------------------------------------------------
std::vector<RocPoint> computeRoc(const Campaign& c, const std::vector<std::optional<io::Json>>& records) {
  std::vector<RocPoint> points;
  for (const std::string& estimator : c.estimators) {
    for (std::size_t t = 0; t < c.roc_thresholds.size(); ++t) {
      RocPoint p;
      p.estimator = estimator;
      p.threshold = c.roc_thresholds[t];
      int detected = 0, false_alarms = 0;
      double healthy_seconds = 0.0;
      bool any = false;
      for (const auto& record : records) {  // in case order: the sums are the same whoever ran the cases
        if (!record || !(*record)["error"].get<std::string>().empty()) continue;
        for (const io::Json& e : (*record)["estimators"]) {
          if (e["estimator"] != estimator) continue;
          any = true;
          const io::Json& sweep = e["sweep"];
          const double delay = number(sweep["detect_delay"][t]);
          false_alarms += sweep["false_alarms"][t].get<int>();
          healthy_seconds += (*record)["healthy_seconds"].get<double>();
          if ((*record)["faulty"].get<bool>()) {
            ++p.faulty_cases;
            if (delay <= c.detection_window) ++detected;
          }
        }
      }
      if (!any) continue;
      p.healthy_hours = healthy_seconds / 3600.0;
      p.detection_probability = p.faulty_cases > 0 ? static_cast<double>(detected) / p.faulty_cases : kNaN;
      p.false_alarms_per_hour = healthy_seconds > 0.0 ? false_alarms / p.healthy_hours : kNaN;
      points.push_back(p);
    }
  }
  return points;
}

void writeTables(const Campaign& c, const std::vector<std::optional<io::Json>>& records, const std::string& out) {
  io::writeFileAtomically((fs::path(out) / "cases.csv").string(), [&](std::ostream& csv) {
    csv << "case,name,base";
    for (const std::string& f : c.factor_names) csv << "," << f;
    csv << ",estimator,faulty,onset,loss,rmse,bias_end,settle_time,detect_delay,false_alarms,verdict,excitation,"
           "outside_design_range,not_excited,healthy,degraded,model_mismatch,decay_rate,design_c_nom,design_beta1,error\n";
    for (const auto& record : records) {
      if (!record) continue;
      const io::Json& r = *record;
      std::ostringstream head;
      head << r["case"].get<std::size_t>() << "," << r["name"].get<std::string>() << ","
           << fs::path(r["base"].get<std::string>()).filename().string();
      for (const std::string& f : c.factor_names) {
        const io::Json& v = r["factors"][f];
        head << "," << (v.is_string() ? v.get<std::string>() : shortest(v.get<double>()));
      }
      std::string error = r["error"].get<std::string>();
      if (!error.empty()) {
        for (char& ch : error) {
          if (ch == ',' || ch == '\n' || ch == '"' || ch == '\r') ch = ' ';
        }
        csv << head.str() << ",,,,,,,,,,,,,,,,,,,," << error << "\n";
        continue;
      }
      for (const io::Json& e : r["estimators"]) {
        csv << head.str() << "," << e["estimator"].get<std::string>() << "," << (r["faulty"].get<bool>() ? 1 : 0) << ","
            << shortest(number(r["onset"])) << "," << shortest(r["loss"].get<double>());
        for (const char* m : {"rmse", "bias_end", "settle_time", "detect_delay"}) csv << "," << shortest(number(e[m]));
        csv << "," << e["false_alarms"].get<int>() << "," << e["verdict"].get<std::string>() << ","
            << shortest(e["excitation"].get<double>()) << "," << shortest(e["outside_design_range"].get<double>());
        for (const io::Json& f : e["verdict_fractions"]) csv << "," << shortest(f.get<double>());
        csv << "," << shortest(r["decay_rate"].get<double>()) << "," << shortest(r["design_damper"]["c_nom"].get<double>()) << ","
            << shortest(r["design_damper"]["beta1"].get<double>()) << ",\n";
      }
    }
  });
  io::writeFileAtomically((fs::path(out) / "roc.csv").string(), [&](std::ostream& csv) {
    csv << "estimator,threshold,detection_probability,false_alarms_per_hour,faulty_cases,healthy_hours\n";
    for (const RocPoint& p : computeRoc(c, records)) {
      csv << p.estimator << "," << shortest(p.threshold) << "," << shortest(p.detection_probability) << ","
          << shortest(p.false_alarms_per_hour) << "," << p.faulty_cases << "," << shortest(p.healthy_hours) << "\n";
    }
  });
}

namespace {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

io::Json distribution(const std::vector<double>& values) {
  return {{"count", values.size()}, {"p05", number(quantile(values, 0.05))}, {"median", number(quantile(values, 0.5))},
          {"p95", number(quantile(values, 0.95))}, {"max", number(quantile(values, 1.0))}};
}

io::Json summarize(const Campaign& c, const std::vector<std::optional<io::Json>>& records, const RunOptions& options) {
  io::Json s;
  s["campaign"] = io::dataFileLabel(c.source);
  s["out"] = options.out;
  s["cases"] = c.cases.size();
  s["detection_window"] = c.detection_window;
  std::size_t done = 0, failed = 0;
  io::Json failures = io::Json::array();
  for (const auto& r : records) {
    if (!r) continue;
    ++done;
    if (!(*r)["error"].get<std::string>().empty()) {
      ++failed;
      if (failures.size() < 20) failures.push_back({{"case", (*r)["case"]}, {"name", (*r)["name"]}, {"error", (*r)["error"]}});
    }
  }
  s["completed"] = done;
  s["failed"] = failed;
  s["failures"] = failures;
  io::Json roc = io::Json::array();
  for (const RocPoint& p : computeRoc(c, records)) {
    roc.push_back({{"estimator", p.estimator}, {"threshold", p.threshold}, {"detection_probability", number(p.detection_probability)},
                   {"false_alarms_per_hour", number(p.false_alarms_per_hour)}});
  }
  s["roc"] = roc;
  // A shipped campaign reruns by its name (`lpvfe campaign quick`), any other by the path it was given.
  const std::string label = io::dataFileLabel(c.source);
  const std::string rerun = options.command.empty() ? "lpvfe campaign " + (label.find('/') == std::string::npos ? label : c.source)
                                                    : options.command;
  io::Json per_estimator = io::Json::object();
  for (const std::string& estimator : c.estimators) {
    std::map<std::string, std::vector<double>> delays;  // by the fault's loss, as text
    std::map<std::string, std::pair<int, int>> detected;  // loss -> (detected, faulty)
    std::vector<double> bias;
    std::vector<std::pair<double, std::size_t>> worst_bias;
    io::Json missed = io::Json::array();
    for (const auto& r : records) {
      if (!r || !(*r)["error"].get<std::string>().empty()) continue;
      for (const io::Json& e : (*r)["estimators"]) {
        if (e["estimator"] != estimator) continue;
        const double b = number(e["bias_end"]);
        const std::size_t index = (*r)["case"].get<std::size_t>();
        if (std::isfinite(b)) {
          bias.push_back(b);
          worst_bias.emplace_back(std::abs(b), index);
        }
        if ((*r)["faulty"].get<bool>()) {
          const std::string loss = shortest(std::round((*r)["loss"].get<double>() * 100.0) / 100.0);
          const double delay = number(e["detect_delay"]);
          auto& d = detected[loss];
          ++d.second;
          if (delay <= c.detection_window) {
            ++d.first;
            delays[loss].push_back(delay);
          } else if (missed.size() < 10) {
            missed.push_back({{"case", index}, {"name", (*r)["name"]}, {"loss", (*r)["loss"]}, {"detect_delay", e["detect_delay"]},
                              {"rerun", rerun + " --only " + std::to_string(index) + " --out " + options.out + "-case" + std::to_string(index)}});
          }
        }
      }
    }
    io::Json by_loss = io::Json::array();
    for (const auto& [loss, d] : detected) {
      by_loss.push_back({{"loss", std::stod(loss)}, {"faulty_cases", d.second}, {"detected", d.first}, {"delay", distribution(delays[loss])}});
    }
    std::sort(worst_bias.begin(), worst_bias.end(), [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
    io::Json worst = io::Json::array();
    for (std::size_t i = 0; i < std::min<std::size_t>(5, worst_bias.size()); ++i) {
      const std::size_t index = worst_bias[i].second;
      worst.push_back({{"case", index}, {"abs_bias_end", worst_bias[i].first},
                       {"rerun", rerun + " --only " + std::to_string(index) + " --out " + options.out + "-case" + std::to_string(index)}});
    }
    per_estimator[estimator] = {{"detection_by_loss", by_loss}, {"bias_end", distribution(bias)}, {"worst_bias", worst}, {"missed", missed}};
  }
  s["estimators"] = per_estimator;
  return s;
}

class Progress {
 public:
  Progress(std::size_t total, std::size_t already, bool enabled)
      : total_(total), done_(already), already_(already), enabled_(enabled), tty_(isatty(2) != 0), start_(std::chrono::steady_clock::now()) {}
  void caseDone(bool failed) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (failed) ++failed_;
    const auto now = std::chrono::steady_clock::now();
    // A terminal gets a line redrawn twice a second; a log file one line every 10 s (and the last).
    const double interval = tty_ ? 0.5 : 10.0;
    if (done_ == total_ || std::chrono::duration<double>(now - last_).count() >= interval) {
      last_ = now;
      print(now);
    }
  }
  void finish() {
    if (enabled_ && tty_) std::cerr << "\n";
  }

 private:
  void print(std::chrono::steady_clock::time_point now) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t run = done_ - already_;
    const double rate = elapsed > 0.0 ? static_cast<double>(run) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
    std::ostringstream line;
    line << "campaign: [" << std::string(static_cast<std::size_t>(filled), '#') << std::string(static_cast<std::size_t>(width - filled), '.')
         << "] " << done_ << "/" << total_ << " cases, " << std::fixed << std::setprecision(2) << rate << " cases/s, ETA "
         << std::setprecision(0) << eta << " s, " << failed_ << " failed";
    std::cerr << (tty_ ? "\r" : "") << line.str() << (tty_ ? "" : "\n") << std::flush;
  }
  std::mutex mutex_;
  std::size_t total_, done_, already_, failed_ = 0;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_, last_{};
};

std::optional<io::Json> loadRecord(const Campaign& c, std::size_t index, const std::string& out) {
  std::ifstream in(recordPath(out, index), std::ios::binary);
  if (!in) return std::nullopt;
  try {
    io::Json j = io::Json::parse(in);
    if (j.value("campaign", "") != c.fingerprint || j.value("case", std::size_t{0}) != index) return std::nullopt;
    return j;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable (an older format): run the case again
  }
}

}  // namespace

bool launchedUnderMpi() { return detail::mpiAvailable() && detail::mpiLauncherPresent(); }

int mpiRankFromLauncher() { return launchedUnderMpi() ? detail::mpiLaunchRank() : 0; }

bool secondaryMpiRank() { return mpiRankFromLauncher() != 0; }

namespace {
// Plant runs a worker may hold simulated ahead, on threads and on MPI ranks alike (a 30 s run is about 3 MB).
constexpr std::size_t kPlantsAhead = 32;
}  // namespace

io::Json runCampaign(const Campaign& c, const RunOptions& options) {
  for (const std::size_t index : options.only) {
    if (index >= c.cases.size()) {
      throw InputError("--only " + std::to_string(index) + ": " + c.source + " has cases 0 to " + std::to_string(c.cases.size() - 1));
    }
  }
  const auto start = std::chrono::steady_clock::now();
  detail::MpiSession mpi;
  const detail::MpiWorld world = mpi.world();
  DesignCache own_designs;
  DesignCache& designs = options.designs ? *options.designs : own_designs;
  detail::PlantPrefetch* plants = nullptr;  // set where an idle worker simulates plants ahead: threads, MPI ranks > 0
  const detail::RunCase run = [&](std::size_t index) { return runCaseWith(c, c.cases[index], designs, {}, plants).dump(); };
  if (mpi.active() && world.rank != 0) {
    // The plants of the cases this rank holds, simulated while it waits for a design (mpi_execution.h).
    // One thread: the rank runs its cases, and its waits, on its main thread.
    std::vector<std::size_t> held;
    std::atomic<std::size_t> running{0};  // the slot of `held` whose case runs (its plant may come ahead too)
    detail::PlantPrefetch prefetch(c, held, running, kPlantsAhead);
    plants = &prefetch;
    detail::mpiWorker(run, designs,
                      detail::WorkerPrefetch{[&held](std::size_t index) { held.push_back(index); },
                                             [&running](std::size_t slot) { running = slot; },
                                             [&prefetch] { return prefetch.prefetchOne(); }, [&prefetch] { return prefetch.used(); }});
    return io::Json::object();
  }

  fs::create_directories(fs::path(options.out) / "cases");
  std::vector<std::optional<io::Json>> records(c.cases.size());
  std::vector<std::size_t> todo;
  std::size_t already = 0;
  for (std::size_t i = 0; i < c.cases.size(); ++i) {
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), i) == options.only.end()) continue;
    if (options.resume) records[i] = loadRecord(c, i, options.out);
    if (records[i]) ++already;
    else todo.push_back(i);
  }
  if (options.limit && todo.size() > *options.limit) todo.resize(*options.limit);
  Progress progress(already + todo.size(), already, options.progress);
  std::mutex records_mutex;
  const detail::StoreCase store = [&](std::size_t index, const std::string& text) {
    io::Json record = io::Json::parse(text);
    // Not fsync'ed (io::Durability::kProcessCrash): a record a power cut leaves short does not parse, and
    // `--resume` runs its case again (loadRecord).
    io::writeFileAtomically(recordPath(options.out, index), [&](std::ostream& o) { o << text << "\n"; },
                            io::Durability::kProcessCrash);
    const bool failed = !record["error"].get<std::string>().empty();
    {
      std::lock_guard<std::mutex> lock(records_mutex);
      records[index] = std::move(record);
    }
    progress.caseDone(failed);
  };

  int jobs = 1;
  std::size_t plants_ahead = 0;
  std::optional<detail::MpiRunCounts> mpi_counts;
  if (mpi.active() && world.size > 1) {
    try {
      mpi_counts = detail::mpiMaster(world, todo, run, store, designs);
    } catch (const std::exception& error) {
      std::cerr << "lpvfe campaign: " << error.what() << " (stopping every MPI rank)\n";
      detail::mpiAbort(1);
    }
    jobs = world.size;
  } else {
    // The default is the core count, but one worker per rank under an MPI launcher (`mpirun -n 1` too):
    // the launcher binds each rank to its core(s), and the ranks are the workers.
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    jobs = options.jobs > 0 ? options.jobs : (mpi.active() ? 1 : cores);
    designs.setVerificationThreads(jobs);
    std::atomic<std::size_t> next{0};
    detail::PlantPrefetch prefetch(c, todo, next, kPlantsAhead);
    plants = &prefetch;
    designs.setIdleWork([&prefetch] { return prefetch.prefetchOne(); });
    struct ClearIdleWork {  // the cache may outlive this run (RunOptions::designs)
      DesignCache& d;
      ~ClearIdleWork() { d.setIdleWork({}); }
    } clear_idle_work{designs};
    std::vector<std::thread> workers;
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto work = [&] {
      for (std::size_t slot; (slot = next.fetch_add(1)) < todo.size();) {
        try {
          store(todo[slot], run(todo[slot]));
        } catch (...) {  // a write failure (a full disk) stops the campaign; a failing case does not get here
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          next = todo.size();
        }
      }
    };
    const int threads = std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, todo.size())));
    for (int w = 1; w < threads; ++w) workers.emplace_back(work);
    work();
    for (std::thread& w : workers) w.join();
    plants_ahead = prefetch.used();
    if (failure) std::rethrow_exception(failure);
  }
  progress.finish();
  writeTables(c, records, options.out);
  io::Json summary = summarize(c, records, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary["ran"] = todo.size();
  summary["resumed"] = already;
  if (mpi_counts) {
    // Every design of the run, made once on the rank that first needed it (rank 0's registry).
    std::size_t made = 0;
    for (const std::size_t n : mpi_counts->made_by_rank) made += n;
    summary["designs"] = made;
    summary["designs_by_rank"] = mpi_counts->made_by_rank;
    plants_ahead = mpi_counts->plants_ahead;  // the other ranks' (rank 0's own cases simulate when they run)
  } else {
    summary["designs"] = designs.designs();
  }
  summary["plants_ahead"] = plants_ahead;  // cases whose plant an idle worker simulated while a design was made
  summary["workers"] = jobs;
  summary["mpi_ranks"] = mpi.active() ? world.size : 0;
  // Part of wall_seconds: MPI's start-up on rank 0 (Open MPI's default transport probing takes about
  // 0.2 s of it on one node; docs/campaigns.md, "MPI: measured").
  summary["mpi_init_seconds"] = mpi.initSeconds();
  summary["wall_seconds"] = wall;
  summary["cases_per_second"] = wall > 0.0 ? static_cast<double>(todo.size()) / wall : 0.0;
  summary["tables"] = {{"cases", (fs::path(options.out) / "cases.csv").string()}, {"roc", (fs::path(options.out) / "roc.csv").string()},
                       {"records", (fs::path(options.out) / "cases").string()}};
  io::writeFileAtomically((fs::path(options.out) / "summary.json").string(), [&](std::ostream& o) { o << summary.dump(2) << "\n"; });
  return summary;
}

}  // namespace lpvfe::campaign
