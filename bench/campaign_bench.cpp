// Throughput of campaign cases (campaign/campaign_runner.h): simulated seconds per CPU second of one case,
// end to end (plant, every estimator, metrics, verdicts, the alarm statistics at every ROC threshold, the
// record), the design already cached, as a campaign's cases see it. One benchmark per case kind, on
// campaigns/quick.toml's first faulty case (12 s, 6 Hz sine road):
//   SineLpv      the LPV observer alone
//   SineLpvSmo   with the sliding-mode estimator (quick.toml's estimators)
//   IsoLpv       the same case on an ISO 8608 class C road at 14.9 m/s (first-order road model)
// Counter "sim_s_per_cpu_s": simulated seconds per CPU second (per core).
#include <benchmark/benchmark.h>

#include "command_allocator_main.h"

#include "lpvfe/campaign/campaign_file.h"
#include "lpvfe/campaign/campaign_runner.h"
#include "lpvfe/io/vehicle_file.h"

namespace {

using namespace lpvfe;

const campaign::Campaign& quick() {
  static const campaign::Campaign c = [] {
    io::setDataDirectory(LPVFE_SOURCE_DIR);
    return campaign::loadCampaign(std::string(LPVFE_SOURCE_DIR) + "/campaigns/quick.toml");
  }();
  return c;
}

void runKind(benchmark::State& state, std::vector<std::string> estimators, bool iso) {
  campaign::Campaign c = quick();
  c.estimators = std::move(estimators);
  campaign::CampaignCase k = c.cases.at(12);  // fault.size 0.2 (quick.toml's grid: 12 draws per loss)
  if (iso) {
    k.spec.drive.road.kind = vehicle::RoadSpec::Kind::kIso8608;
    k.spec.drive.road.iso_class = 'C';
    k.spec.drive.road.speed = 14.9;
  }
  campaign::DesignCache designs;
  const io::Json warm = campaign::runCase(c, k, designs);  // the design, outside the timing
  if (!warm["error"].get<std::string>().empty()) {
    state.SkipWithError(warm["error"].get<std::string>().c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(campaign::runCase(c, k, designs));
  state.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(k.spec.drive.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_CampaignCase_SineLpv(benchmark::State& state) { runKind(state, {"lpv"}, false); }
void BM_CampaignCase_SineLpvSmo(benchmark::State& state) { runKind(state, {"lpv", "smo"}, false); }
void BM_CampaignCase_IsoLpv(benchmark::State& state) { runKind(state, {"lpv"}, true); }

BENCHMARK(BM_CampaignCase_SineLpv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CampaignCase_SineLpvSmo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CampaignCase_IsoLpv)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return lpvfe::bench::runWithTheCommandsAllocator(argc, argv); }
