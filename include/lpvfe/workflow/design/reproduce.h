#pragma once
// Reproduce the paper (`lpvfe reproduce`, GPL side: it designs): every figure and table from one call.
// Runs, through the workflows, the same stages a user would type:
//   design (banded, the default), design (paper-vertex), design (bench road model), analyze x2,
//   simulate bench-identification + identify (Fig 3), simulate paper-sim (Figs 8-11),
//   simulate paper-appendix-a (Figs A.16-A.18), simulate paper-bench (Figs 12-15), figures, report
// and writes each stage's JSON summary (design.json, analysis.json, paper-sim.json, ...), its log
// (logs/<stage>.log), the figures and index.html (report/paper_report.h) and reproduce.json. Paths inside
// the summaries are relative to the output directory, which appears complete or not at all
// (report/staged_directory.h). quick compresses every scenario to kQuickDuration seconds, verifies on
// kQuickPoints frozen rho values and fixes identify's derivative filter: a fast look, said so on the page.
#include <ostream>
#include <string>

#include "lpvfe/io/json.h"

namespace lpvfe::workflow {

inline constexpr double kQuickDuration = 5.0;  // s, every scenario in quick mode
inline constexpr int kQuickPoints = 21;        // frozen rho values of the verification in quick mode
inline constexpr double kQuickCutoff = 100.0;  // Hz: identify's z_def_dot filter in quick mode

struct ReproduceOptions {
  std::string out = "out/paper";  // the report directory (replaced as a whole at the end)
  bool quick = false;
  // A data directory to read the shipped scenarios/ and designs/ from; empty: the first data directory that has
  // each file (io/data_directory.h: $LPVFE_DATA_DIR, then the executable's share/lpvfe).
  std::string data_dir;
};

// Progress ("reproduce: [k/12] stage"), a failed stage's log tail and the closing table go to `log`.
// Returns reproduce.json's content plus "seconds" (the whole run) and "index" (the page's path). A stage
// that fails throws (its log kept in the staging directory's logs/ until the directory is dropped).
io::Json reproduce(const ReproduceOptions& options, std::ostream& log);

}  // namespace lpvfe::workflow
