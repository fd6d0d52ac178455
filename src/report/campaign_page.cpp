#include "lpvfe/report/campaign_page.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/report/gnuplot.h"
#include "lpvfe/report/html.h"

namespace lpvfe::report {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The campaign's tables as text: they have no quoted cells (campaign_runner.cpp writes the error column with
// its commas and quotes replaced), so a line splits at every comma.
struct TextTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path + ": no column '" + name + "' (is it a campaign's table?)");
    return static_cast<std::size_t>(it - header.begin());
  }
};

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

TextTable readTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read (is the directory a campaign's output?)");
  TextTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty, no header");
  t.header = splitLine(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    t.rows.push_back(splitLine(line));
    t.rows.back().resize(t.header.size());
  }
  return t;
}

double cellNumber(const std::string& cell) {
  if (cell.empty()) return kNaN;
  try {
    return std::stod(cell);
  } catch (const std::exception&) {
    return kNaN;
  }
}

io::Json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read (is the directory a campaign's output?)");
  try {
    return io::Json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

std::vector<std::string> estimatorsOf(const TextTable& roc) {
  std::vector<std::string> names;
  const std::size_t e = roc.column("estimator");
  for (const auto& row : roc.rows) {
    if (std::find(names.begin(), names.end(), row[e]) == names.end()) names.push_back(row[e]);
  }
  return names;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double position = q * static_cast<double>(v.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, v.size() - 1);
  return v[below] + (position - static_cast<double>(below)) * (v[above] - v[below]);
}

struct Drawn {
  std::string name, html;
};

// A figure of one panel over `x_column` (every figure of the page is one).
Figure onePanel(const std::string& name, const std::string& title, const std::string& x_column, const std::string& x_label, Panel panel) {
  Figure f;
  f.name = name;
  f.title = title;
  f.x_column = x_column;
  f.x_label = x_label;
  f.panels.push_back(std::move(panel));
  return f;
}

Drawn draw(const Figure& figure, const io::TimeSeries& data, const std::string& dir, const std::string& gnuplot,
           const std::string& caption) {
  const RenderedFigure files = renderFigure(figure, data, dir, gnuplot);
  return {figure.name, "<h3>" + escapeHtml(figure.title) + "</h3>\n" +
                           figureBlock(files.png, "report/" + figure.name, figure.title, escapeHtml(caption))};
}

// The ROC of one estimator: its rows of roc.csv with a defined detection probability and false-alarm rate.
std::string rocSection(const TextTable& roc, const std::string& estimator, const std::string& dir, const std::string& gnuplot,
                       std::vector<std::string>& figures) {
  const std::size_t e = roc.column("estimator"), th = roc.column("threshold"), pd = roc.column("detection_probability"),
                    fa = roc.column("false_alarms_per_hour"), fc = roc.column("faulty_cases"), hh = roc.column("healthy_hours");
  std::vector<double> x, y;
  std::ostringstream table;
  table << "<table class=\"roc\"><tr><th>threshold</th><th>detection probability</th><th>false alarms per hour</th>"
           "<th>faulty cases</th><th>healthy hours</th></tr>\n";
  for (std::size_t r = 0; r < roc.rows.size(); ++r) {
    const auto& row = roc.rows[r];
    if (row[e] != estimator) continue;
    const std::string source = escapeHtml(estimator) + "@" + std::to_string(r);
    table << "<tr>";
    for (const std::size_t c : {th, pd, fa, fc, hh}) {
      table << "<td class=\"num\" data-roc=\"" << source << "\" data-col=\"" << escapeHtml(roc.header[c]) << "\">"
            << formatNumber(cellNumber(row[c])) << "</td>";
    }
    table << "</tr>\n";
    const double p = cellNumber(row[pd]), f = cellNumber(row[fa]);
    if (std::isfinite(p) && std::isfinite(f)) {
      x.push_back(f);
      y.push_back(p);
    }
  }
  table << "</table>\n";
  std::string html = "<h2>ROC: " + escapeHtml(estimator) + "</h2>\n";
  if (x.size() >= 2) {
    io::TimeSeries data;
    data.add("false_alarms_per_hour", x);
    data.add("detection_probability", y);
    Panel panel = makePanel("detection probability", {{"detection_probability", estimator, Curve::Style::kPoints}});
    panel.y_range = std::make_pair(0.0, 1.0);
    const Figure f = onePanel("roc-" + estimator,
                              "ROC of " + estimator + ": detection probability against false alarms per hour (one point per threshold)",
                              "false_alarms_per_hour", "false alarms per hour", panel);
    const Drawn d = draw(f, data, dir, gnuplot, "From roc.csv: every alarm threshold of the campaign, counted over the stored alarm statistics.");
    figures.push_back(d.name);
    html += d.html;
  } else {
    html += "<p class=\"note\">Fewer than two ROC points with faulty and healthy time: no curve drawn.</p>\n";
  }
  return html + table.str();
}

// Delay against the loss and the bias histogram of one estimator, from cases.csv.
std::string casesSection(const TextTable& cases, const std::string& estimator, double detection_window, const std::string& dir,
                         const std::string& gnuplot, std::vector<std::string>& figures) {
  const std::size_t e = cases.column("estimator"), faulty = cases.column("faulty"), loss = cases.column("loss"),
                    delay = cases.column("detect_delay"), bias = cases.column("bias_end");
  std::map<double, std::vector<double>> delays;  // by the loss in %, rounded to 1 %
  std::map<double, std::pair<int, int>> counts;  // detected, faulty
  std::vector<double> biases;
  for (const auto& row : cases.rows) {
    if (row[e] != estimator) continue;
    const double b = cellNumber(row[bias]);
    if (std::isfinite(b)) biases.push_back(b);
    if (row[faulty] != "1") continue;
    const double l = std::round(cellNumber(row[loss]) * 100.0);
    auto& c = counts[l];
    ++c.second;
    const double d = cellNumber(row[delay]);
    if (std::isfinite(d) && d <= detection_window) {
      ++c.first;
      delays[l].push_back(d);
    }
  }
  std::string html = "<h2>Delay and bias: " + escapeHtml(estimator) + "</h2>\n";
  std::ostringstream table;
  table << "<table class=\"delay\"><tr><th>loss (%)</th><th>faulty cases</th><th>detected</th><th>median delay (s)</th>"
           "<th>95 % of delays within (s)</th></tr>\n";
  io::TimeSeries delay_data;
  std::vector<double> x, median, p95;
  for (const auto& [l, c] : counts) {
    const double m = quantile(delays[l], 0.5), q = quantile(delays[l], 0.95);
    table << "<tr><td class=\"num\">" << formatNumber(l) << "</td><td class=\"num\">" << c.second << "</td><td class=\"num\">"
          << c.first << "</td><td class=\"num\">" << formatNumber(m) << "</td><td class=\"num\">" << formatNumber(q) << "</td></tr>\n";
    if (std::isfinite(m)) {
      x.push_back(l);
      median.push_back(m);
      p95.push_back(q);
    }
  }
  table << "</table>\n";
  if (x.size() >= 2) {
    delay_data.add("loss_percent", x);
    delay_data.add("median_delay", median);
    delay_data.add("p95_delay", p95);
    const Figure f = onePanel("delay-" + estimator, "Detection delay of " + estimator + " against the fault's loss (detected cases)",
                              "loss_percent", "loss 1 - alpha (%)",
                              makePanel("detection delay (s)", {{"median_delay", "median", Curve::Style::kPoints},
                                                                {"p95_delay", "95th percentile", Curve::Style::kPoints}}));
    const Drawn d = draw(f, delay_data, dir, gnuplot, "From cases.csv: the delays of the faulty cases detected within the detection window.");
    figures.push_back(d.name);
    html += d.html;
  }
  html += table.str();
  if (biases.size() >= 2) {
    const double lo = quantile(biases, 0.0), hi = quantile(biases, 1.0);
    constexpr int kBins = 30;
    const double width = hi > lo ? (hi - lo) / kBins : 1.0;
    std::vector<double> centre(kBins), count(kBins, 0.0);
    for (int i = 0; i < kBins; ++i) centre[i] = lo + (i + 0.5) * width;
    for (const double b : biases) count[std::min(kBins - 1, static_cast<int>((b - lo) / width))] += 1.0;
    io::TimeSeries data;
    data.add("bias_end", centre);
    data.add("cases", count);
    const Figure f = onePanel("bias-" + estimator, "End-of-run bias of " + estimator + " (alpha_hat - alpha), over every case", "bias_end",
                              "bias at the end of the run (alpha_hat - alpha)", makePanel("cases", {{"cases", "cases per bin", Curve::Style::kSteps}}));
    const Drawn d = draw(f, data, dir, gnuplot, "From cases.csv: " + std::to_string(biases.size()) + " cases in " +
                                                    std::to_string(kBins) + " bins; median " + formatNumber(quantile(biases, 0.5)) +
                                                    ", 5-95 % " + formatNumber(quantile(biases, 0.05)) + " to " +
                                                    formatNumber(quantile(biases, 0.95)) + ".");
    figures.push_back(d.name);
    html += d.html;
  }
  return html;
}

std::string worstSection(const io::Json& summary, const std::string& estimator) {
  const io::Json* e = summary.contains("estimators") && summary["estimators"].contains(estimator) ? &summary["estimators"][estimator] : nullptr;
  if (!e) return "";
  std::ostringstream html;
  html << "<h2>Worst cases: " << escapeHtml(estimator) << "</h2>\n<table class=\"worst\"><tr><th>case</th><th>why</th><th>rerun alone</th></tr>\n";
  for (const io::Json& w : e->value("worst_bias", io::Json::array())) {
    html << "<tr><td class=\"num\">" << w["case"].get<std::size_t>() << "</td><td>|bias| " << formatJsonValue(w["abs_bias_end"])
         << "</td><td><code>" << escapeHtml(w["rerun"].get<std::string>()) << "</code></td></tr>\n";
  }
  for (const io::Json& m : e->value("missed", io::Json::array())) {
    html << "<tr><td class=\"num\">" << m["case"].get<std::size_t>() << "</td><td>missed, loss " << formatJsonValue(m["loss"])
         << "</td><td><code>" << escapeHtml(m["rerun"].get<std::string>()) << "</code></td></tr>\n";
  }
  html << "</table>\n";
  return html.str();
}

}  // namespace

bool isCampaignDirectory(const std::string& dir) {
  return fs::is_directory(dir) && fs::is_regular_file(fs::path(dir) / "roc.csv") && fs::is_regular_file(fs::path(dir) / "cases.csv");
}

CampaignPage writeCampaignPage(const std::string& campaign_dir, const std::string& gnuplot) {
  const fs::path dir(campaign_dir);
  const TextTable roc = readTable((dir / "roc.csv").string());
  const TextTable cases = readTable((dir / "cases.csv").string());
  const io::Json summary = readJson((dir / "summary.json").string());
  const fs::path figures_dir = dir / "report";
  fs::create_directories(figures_dir);
  const double window = summary.value("detection_window", 2.0);

  CampaignPage page;
  std::ostringstream body;
  body << "<h1>lpvfe campaign: " << escapeHtml(summary.value("campaign", std::string(campaign_dir))) << "</h1>\n<p>"
       << summary.value("completed", std::size_t{0}) << " of " << summary.value("cases", std::size_t{0}) << " cases done, "
       << summary.value("failed", std::size_t{0}) << " failed; " << formatNumber(summary.value("wall_seconds", kNaN)) << " s wall on "
       << summary.value("workers", 0) << " workers. Tables: <a href=\"cases.csv\">cases.csv</a>, <a href=\"roc.csv\">roc.csv</a>, "
       << "<a href=\"summary.json\">summary.json</a>. A fault counts as detected when alarmed within " << formatNumber(window)
       << " s of its onset.</p>\n";
  for (const std::string& estimator : estimatorsOf(roc)) {
    body << rocSection(roc, estimator, figures_dir.string(), gnuplot, page.figures);
    body << casesSection(cases, estimator, window, figures_dir.string(), gnuplot, page.figures);
    body << worstSection(summary, estimator);
  }
  page.index = (dir / "index.html").string();
  const std::string html = htmlPage("lpvfe campaign: " + summary.value("campaign", std::string(campaign_dir)), body.str());
  io::writeFileAtomically(page.index, [&](std::ostream& o) { o << html; });
  return page;
}

}  // namespace lpvfe::report
