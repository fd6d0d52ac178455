#pragma once
// Runs a campaign (campaign_file.h) and writes its results to a directory (docs/campaigns.md):
//   cases/<index>.json  one per case, written atomically as soon as the case ends: its factors, per
//                       estimator the metrics, the verdicts and the alarm statistics at every ROC
//                       threshold; a failed case holds its error. `resume` keeps the ones already there.
//   cases.csv           one row per case and estimator: case, name, base, the factors, every metric
//   roc.csv             estimator, threshold, detection probability, false alarms per hour, from the stored
//                       per-threshold statistics (no rerun)
//   summary.json        counts, the ROC, the delay against fault size, the bias distribution, the worst
//                       cases with the command that reruns each alone, timing
// Determinism: a case's result depends only on its spec (its draws depend only on the seed and its index),
// so every file but the timing is bit-identical whatever the number of threads or MPI ranks and the order
// in which cases finish; the tables are always built from the stored per-case JSON.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/campaign/campaign_file.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/lpv/augmented_model.h"
#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::campaign {

namespace detail {
class DesignExchange;  // src/campaign/design_exchange.h: the designs of the other MPI ranks
}

// One design per (vehicle, damper, road model, sample time, synthesis settings), shared by every case and
// thread that asks for it. The first caller designs (the SDP solver serialises itself: lmi's CSDP mutex),
// the others wait for that design instead of repeating it.
class DesignCache {
 public:
  io::GainsFile get(const vehicle::VehicleParameters& vehicle, const std::string& vehicle_file, const lpv::RoadModel& road,
                    double sample_time, const lpv::SynthesisSettings& settings);
  std::size_t designs() const;  // distinct designs made (or failed)
  // Threads of each design's verification (lpv::verifyDesign): the run's worker count, since a campaign's
  // first cases all wait for their design (the quick campaign's one design was half of its 1-worker time,
  // and serial). The designs are the same for any count.
  void setVerificationThreads(int threads) { verification_threads_ = std::max(1, threads); }
  // Work for a caller that would wait for a design another thread is making: called (outside every lock)
  // while the design is not ready, as long as it returns true (it did something); then the caller waits.
  // Empty: wait at once. Set before the workers start, cleared after they end.
  void setIdleWork(std::function<bool()> work) { idle_work_ = std::move(work); }
  // Under MPI (runCampaign sets it on every rank for the run): a design another rank makes is taken from it
  // instead of being made again. Null: every design is made here.
  void setExchange(detail::DesignExchange* exchange) { exchange_ = exchange; }

 private:
  struct Entry;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>> entries_;
  int verification_threads_ = 1;
  std::function<bool()> idle_work_;
  detail::DesignExchange* exchange_ = nullptr;
};

// A case's alarm statistics at one threshold (the fault alarm's other settings as in `verdict`).
struct ThresholdStatistics {
  double threshold = 0.0;
  double detect_delay = 0.0;  // s, onset to the first alarm at or after it; NaN if none (or no fault)
  int false_alarms = 0;       // rising edges before the onset (anywhere without a fault)
};

// Runs case `k` of `c` and returns its record (the per-case JSON). Never throws for a failing case: the
// record then holds "error".
io::Json runCase(const Campaign& c, const CampaignCase& k, DesignCache& designs,
                 const estimation::VerdictOptions& verdict = {});

struct RunOptions {
  std::string out = "out/campaign";
  int jobs = 0;             // worker threads; 0: the core count (1 per rank under MPI)
  bool resume = false;      // keep the cases whose record is already in out/cases (same campaign)
  std::optional<std::size_t> limit;  // run at most this many new cases, then stop (a partial run)
  std::vector<std::size_t> only;     // run only these case indices (empty: all)
  bool progress = true;     // a progress line with rate and ETA on stderr
  std::string command;      // how the campaign was started, for the rerun commands of the worst cases
  // The design cache to use (it must outlive the call); null: a fresh one for this run. Sharing one lets
  // successive runs in a process (the tests) design each observer once.
  DesignCache* designs = nullptr;
};

// Runs the campaign: locally on `jobs` threads, or under mpirun (when built with LPVFE_MPI and launched by
// mpirun/srun) spread over the ranks with dynamic load balancing, rank 0 gathering and writing. Returns
// the summary (also out/summary.json) on rank 0; an empty object on the other ranks.
io::Json runCampaign(const Campaign& c, const RunOptions& options);

// Whether this process was started by an MPI launcher (and the build has MPI).
bool launchedUnderMpi();
// This process's MPI rank as the launcher's environment gives it (0 without a launcher), and whether it is
// a rank other than 0: known before MPI starts, so also when the campaign file is refused before any rank
// talks to another. Rank 0 reports for the run (the one JSON object on stdout).
int mpiRankFromLauncher();
bool secondaryMpiRank();

// The tables and the summary from stored records (the per-case JSON, by case index; missing cases are
// left out). Exposed for the tests.
void writeTables(const Campaign& c, const std::vector<std::optional<io::Json>>& records, const std::string& out);
struct RocPoint {
  std::string estimator;
  double threshold = 0.0;
  double detection_probability = 0.0;  // faulty cases alarmed within detection_window of the onset
  double false_alarms_per_hour = 0.0;  // over the healthy time (a faulty case's before its onset)
  int faulty_cases = 0;
  double healthy_hours = 0.0;
};
std::vector<RocPoint> computeRoc(const Campaign& c, const std::vector<std::optional<io::Json>>& records);

}  // namespace lpvfe::campaign
