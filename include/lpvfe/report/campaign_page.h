#pragma once
// The HTML page of a campaign's results (docs/campaigns.md): written by `lpvfe campaign` into its output
// directory and by `lpvfe report DIR` for a campaign directory. Read from DIR's tables, never by rerunning:
//   roc.csv     the ROC of each estimator (detection probability against false alarms per hour, one point
//               per alarm threshold): one figure per estimator and the table of its points
//   cases.csv   the detection delay against the fault's loss (one point per detected faulty case) and the
//               distribution of the end-of-run bias (a histogram), per estimator
//   summary.json  the worst cases by |bias| and the missed detections, each with the command that reruns it
// Figures as everywhere in the reports (report/gnuplot.h): DIR/report/<figure>.{png,svg,csv,gp}; the page
// DIR/index.html embeds every PNG, so it stands alone. Each ROC table cell carries data-roc="ESTIMATOR@ROW"
// (its row in roc.csv, from 0), so a test or a reader can check it against the file.
// Errors: a directory without roc.csv, cases.csv or summary.json, or a table without its columns: InputError
// naming the file; gnuplot failing: std::runtime_error (report/gnuplot.h).
#include <string>
#include <vector>

namespace lpvfe::report {

struct CampaignPage {
  std::string index;                 // DIR/index.html
  std::vector<std::string> figures;  // the figures' names, in page order
};

// Draws the figures with `gnuplot` (findGnuplot()) and writes DIR/index.html atomically.
CampaignPage writeCampaignPage(const std::string& campaign_dir, const std::string& gnuplot);

// Whether `dir` holds a campaign's tables (roc.csv and cases.csv): what `lpvfe report` tells it by.
bool isCampaignDirectory(const std::string& dir);

}  // namespace lpvfe::report
