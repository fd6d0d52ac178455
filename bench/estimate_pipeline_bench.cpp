// The streamed `lpvfe estimate` pipeline (sim/streaming_estimate.h) in rows per second: log checks, the
// unit check on the first 60 s, the noise prefix, the LPV observer with its alarm and verdict, running
// metrics and verdict summaries. BM_EstimatePipeline without CSV (rows from memory, no output: the target
// is >= 5 M rows/s per core); BM_EstimatePipelineCsv with the CSV parsed from a file (io::CsvReader) and
// the output formatted (io::CsvWriter) into a stream that discards it (no disk in the figure).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <streambuf>

#include "bench_design.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/io/csv_reader.h"
#include "lpvfe/io/csv_writer.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/sim/streaming_estimate.h"

namespace lpvfe::bench {
namespace {

// One hour at 1 kHz per iteration: the fixed costs (the unit check on the first 60 s, the median of the
// noise prefix) weigh as little as in a long log, which is what streaming is for.
constexpr std::size_t kRows = 3600000;

// 60 s of a simulated drive (sine road, a fault step at 30 s): t, z_def, zs_ddot, d_c, alpha.
const io::TimeSeries& drive() {
  static const io::TimeSeries log = [] {
    io::setDataDirectory(LPVFE_SOURCE_DIR);
    sim::Scenario s = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/paper-appendix-a.toml");
    s.duration = 60.0;
    s.fault.t_start = 30.0;
    const io::TimeSeries run = sim::simulatePlant(s);
    io::TimeSeries kept;
    kept.source = "bench drive";
    for (const char* name : {"t", "z_def", "zs_ddot", "d_c", "alpha"}) kept.add(name, run.column(name));
    return kept;
  }();
  return log;
}

// The drive repeated for `rows` rows with a continuous time column.
class RepeatedDrive final : public io::RowSource {
 public:
  explicit RepeatedDrive(std::size_t rows) : rows_(rows), log_(drive()) { names_ = log_.names; }
  const std::string& source() const override { return log_.source; }
  bool next(double* values) override {
    if (k_ >= rows_) return false;
    const std::size_t r = k_ % (log_.rows() - 1);
    values[0] = 0.001 * static_cast<double>(k_);
    for (std::size_t c = 1; c < log_.columns.size(); ++c) values[c] = log_.columns[c][r];
    ++k_;
    return true;
  }
  std::optional<double> lastValue(std::size_t) const override { return 0.001 * static_cast<double>(rows_ - 1); }

 private:
  std::size_t rows_, k_ = 0;
  const io::TimeSeries& log_;
};

sim::StreamingEstimateSetup lpvSetup() {
  sim::StreamingEstimateSetup setup;
  setup.gains = &defaultBenchGains();
  setup.suffixes = {""};
  setup.estimators.push_back(estimation::makeEstimators({"lpv"}, defaultBenchGains()));
  setup.limits = sim::plausibilityLimits(defaultBenchGains().vehicle);
  return setup;
}

void BM_EstimatePipeline(benchmark::State& state) {
  for (auto _ : state) {
    RepeatedDrive rows(kRows);
    sim::StreamingEstimateSetup setup = lpvSetup();
    benchmark::DoNotOptimize(sim::estimateStream(rows, setup, nullptr));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kRows));
}

struct Discard : std::streambuf {
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

void BM_EstimatePipelineCsv(benchmark::State& state) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "lpvfe-estimate-pipeline-bench.csv";
  {
    std::ofstream out(path);
    io::CsvWriter writer(out, path.string());
    writer.begin(drive().names);
    RepeatedDrive rows(kRows);
    double row[5];
    while (rows.next(row)) writer.row(row);
  }
  for (auto _ : state) {
    io::CsvReader rows(path.string());
    Discard discard;
    std::ostream sink_stream(&discard);
    io::CsvWriter sink(sink_stream, "discarded");
    sim::StreamingEstimateSetup setup = lpvSetup();
    benchmark::DoNotOptimize(sim::estimateStream(rows, setup, &sink));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kRows));
  std::filesystem::remove(path);
}

}  // namespace

BENCHMARK(BM_EstimatePipeline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EstimatePipelineCsv)->Unit(benchmark::kMillisecond);

}  // namespace lpvfe::bench

BENCHMARK_MAIN();
