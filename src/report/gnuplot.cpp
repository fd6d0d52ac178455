#include "lpvfe/report/gnuplot.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "lpvfe/io/atomic_file.h"
#include "lpvfe/version.h"

namespace lpvfe::report {
namespace {

namespace fs = std::filesystem;

// Okabe-Ito: distinguishable with the common colour-vision deficiencies and in grey print.
constexpr std::array<const char*, 7> kPalette = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                 "#E69F00", "#56B4E9", "#F0E442"};

// A gnuplot double-quoted string: backslash and double quote escaped, line breaks become spaces.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n' || c == '\r') c = ' ';
    out += c;
  }
  out += '"';
  return out;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `executable` with `arguments` in `directory`, stdout to /dev/null and stderr into `stderr_path`.
// Returns the wait status. Only async-signal-safe calls between fork and exec.
int runProcess(const std::string& executable, const std::vector<std::string>& arguments, const std::string& directory,
               const std::string& stderr_path) {
  std::vector<std::string> storage;
  storage.push_back(executable);
  storage.insert(storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start ") + executable + ": " + std::strerror(errno));
  if (pid == 0) {
    if (!directory.empty() && chdir(directory.c_str()) != 0) _exit(126);
    const int null_fd = open("/dev/null", O_RDWR);
    const int err_fd = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (null_fd < 0 || err_fd < 0) _exit(126);
    dup2(null_fd, STDIN_FILENO);
    dup2(null_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waiting for ") + executable + ": " + std::strerror(errno));
  }
  return status;
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "wait status " + std::to_string(status);
}

std::size_t columnNumber(const io::TimeSeries& data, const std::string& name, const std::string& figure) {
  const auto it = std::find(data.names.begin(), data.names.end(), name);
  if (it == data.names.end()) {
    throw std::invalid_argument("figure '" + figure + "': the data have no column '" + name + "'");
  }
  return static_cast<std::size_t>(it - data.names.begin()) + 1;
}

std::string plotBody(const Figure& figure, const io::TimeSeries& data, const std::string& csv_file) {
  std::ostringstream s;
  const std::size_t x = columnNumber(data, figure.x_column, figure.name);
  s << "set multiplot layout " << figure.panels.size() << ",1 title " << quoted(figure.title) << " font ',13'\n";
  if (figure.log_x) s << "set logscale x\n";
  else s << "unset logscale x\n";
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    const auto& x_range = panel.x_range ? panel.x_range : figure.x_range;
    if (x_range) s << "set xrange [" << x_range->first << ":" << x_range->second << "]\n";
    else s << "set xrange [*:*]\n";
    const bool last = p + 1 == figure.panels.size() || panel.x_range || figure.panels[p + 1].x_range;
    s << "set ylabel " << quoted(panel.y_label) << "\n";
    if (panel.title.empty()) s << "unset title\n";
    else s << "set title " << quoted(panel.title) << "\n";
    if (last) s << "set xlabel " << quoted(figure.x_label) << "\nset format x '%g'\n";
    else s << "unset xlabel\nset format x ''\n";
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const Curve& curve : panel.curves) {
      const auto& xs = data.columns[x - 1];
      const auto& ys = data.columns[columnNumber(data, curve.column, figure.name) - 1];
      for (std::size_t i = 0; i < ys.size(); ++i) {
        if (x_range && !(xs[i] >= x_range->first && xs[i] <= x_range->second)) continue;
        if (std::isfinite(ys[i])) low = std::min(low, ys[i]), high = std::max(high, ys[i]);
      }
    }
    if (panel.y_range) {
      s << "set yrange [" << panel.y_range->first << ":" << panel.y_range->second << "]\n";
    } else if (low == high) {  // a constant (a fixed duty cycle): gnuplot would warn about an empty range
      const double pad = 0.1 * std::abs(low) + 1.0;
      s << "set yrange [" << low - pad << ":" << high + pad << "]\n";
    } else {
      s << "set yrange [*:*]\n";
    }
    // Objects persist across the panels of a multiplot: each panel sets its own.
    s << "unset object\n";
    int object = 1;
    for (const Band& band : panel.bands) {
      if (!(band.low < band.high) || band.colour.size() != 7 || band.colour[0] != '#') {
        throw std::invalid_argument("figure '" + figure.name + "': a band needs low < high and a '#rrggbb' colour");
      }
      const auto edge = [](double y, const char* beyond) {
        std::ostringstream text;
        if (std::isfinite(y)) text << "first " << y;
        else text << beyond;
        return text.str();
      };
      s << "set object " << object++ << " rect from graph 0, " << edge(band.low, "graph 0") << " to graph 1, "
        << edge(band.high, "graph 1") << " fc rgb '" << band.colour << "' fs transparent solid 0.3 noborder front\n";
    }
    std::vector<std::string> items, truths;  // the truth is drawn last, on top of the estimates
    std::size_t colour = 0;
    for (const Curve& curve : panel.curves) {
      const std::size_t y = columnNumber(data, curve.column, figure.name);
      std::ostringstream item;
      item << quoted(csv_file) << " using " << x << ":" << y;
      switch (curve.style) {
        case Curve::Style::kTruth: item << " with lines ls 20"; break;
        case Curve::Style::kThin: item << " with lines ls " << 11 + colour++ % kPalette.size(); break;
        case Curve::Style::kSteps: item << " with steps ls " << 1 + colour++ % kPalette.size(); break;
        case Curve::Style::kSignal: item << " with lines ls " << 1 + colour++ % kPalette.size(); break;
        case Curve::Style::kPoints: item << " with linespoints ls " << 1 + colour++ % kPalette.size() << " pt 7 ps 0.8"; break;
      }
      item << " title " << quoted(curve.title);
      (curve.style == Curve::Style::kTruth ? truths : items).push_back(item.str());
    }
    items.insert(items.end(), truths.begin(), truths.end());
    for (const HorizontalLine& line : panel.lines) {
      std::ostringstream item;
      item << line.y << " with lines ls 21 " << (line.title.empty() ? std::string("notitle") : "title " + quoted(line.title));
      items.push_back(item.str());
    }
    for (const Band& band : panel.bands) {
      if (band.title.empty()) continue;
      std::ostringstream item;
      item << "keyentry with boxes fc rgb '" << band.colour << "' fs transparent solid 0.3 noborder title " << quoted(band.title);
      items.push_back(item.str());
    }
    s << "plot ";
    for (std::size_t i = 0; i < items.size(); ++i) s << (i ? ", \\\n     " : "") << items[i];
    s << "\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

}  // namespace

std::string findGnuplot() {
  std::string candidate;
  if (const char* env = std::getenv("LPVFE_GNUPLOT"); env != nullptr && *env != '\0') {
    candidate = env;
  } else if (const char* path = std::getenv("PATH"); path != nullptr) {
    std::stringstream dirs(path);
    for (std::string dir; std::getline(dirs, dir, ':');) {
      const fs::path file = fs::path(dir.empty() ? "." : dir) / "gnuplot";
      if (access(file.c_str(), X_OK) == 0 && !fs::is_directory(file)) {
        candidate = file.string();
        break;
      }
    }
  }
  const std::string install = "install it with `sudo apt-get install gnuplot-nox` (scripts/setup.sh does)";
  if (candidate.empty()) throw std::runtime_error("gnuplot not found on PATH: " + install);
  if (access(candidate.c_str(), X_OK) != 0) throw std::runtime_error("gnuplot '" + candidate + "' is not an executable file: " + install);
  const fs::path log = fs::temp_directory_path() / ("lpvfe-gnuplot-version-" + std::to_string(getpid()) + ".log");
  const int status = runProcess(candidate, {"--version"}, "", log.string());
  std::error_code ignored;
  fs::remove(log, ignored);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("gnuplot '" + candidate + "' does not run (" + describeStatus(status) + "): " + install);
  }
  return candidate;
}

std::string gnuplotScript(const Figure& figure, const io::TimeSeries& data, const std::string& csv_file) {
  if (figure.panels.empty()) throw std::invalid_argument("figure '" + figure.name + "' has no panel");
  const int height = 70 + figure.panel_height * static_cast<int>(figure.panels.size());
  std::ostringstream s;
  s << "# " << figure.title << "\n# Written by lpvfe " << kVersion << ". Redraw: gnuplot " << figure.name << ".gp\n"
    << "set datafile separator comma\nset datafile columnheaders\nset encoding utf8\n"
    << "set grid lc rgb '#d9d9d9' lw 1\nset border lc rgb '#404040'\nset tics nomirror\n"
    << "set key outside right top Left reverse samplen 2.5 spacing 1.2 width 1\n"
    << "set lmargin 12\nset rmargin 40\n";
  for (std::size_t i = 0; i < kPalette.size(); ++i) {
    s << "set style line " << i + 1 << " lc rgb '" << kPalette[i] << "' lw 1.6 dt 1\n";
    s << "set style line " << i + 11 << " lc rgb '" << kPalette[i] << "' lw 0.8 dt 1\n";
  }
  s << "set style line 20 lc rgb '#000000' lw 2.4 dt 2\nset style line 21 lc rgb '#7f7f7f' lw 1.2 dt 3\n";
  const std::string body = plotBody(figure, data, csv_file);
  s << "\nset terminal pngcairo size " << figure.width << "," << height
    << " noenhanced font 'Sans,11' background rgb 'white'\nset output " << quoted(figure.name + ".png") << "\n"
    << body << "set output\n"
    << "\nset terminal svg size " << figure.width << "," << height
    << " noenhanced font 'Sans,11' background rgb 'white'\nset output " << quoted(figure.name + ".svg") << "\n"
    << body << "set output\n";
  return s.str();
}

RenderedFigure renderFigure(const Figure& figure, const io::TimeSeries& data, const std::string& directory,
                            const std::string& gnuplot) {
  if (figure.name.empty() || figure.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") != std::string::npos) {
    throw std::invalid_argument("figure name '" + figure.name + "': letters, digits, '-' and '_' only");
  }
  const fs::path dir(directory);
  RenderedFigure files{(dir / (figure.name + ".csv")).string(), (dir / (figure.name + ".gp")).string(),
                       (dir / (figure.name + ".png")).string(), (dir / (figure.name + ".svg")).string()};
  const std::string script = gnuplotScript(figure, data, figure.name + ".csv");
  io::writeTimeSeriesCsv(data, files.csv);
  io::writeFileAtomically(files.script, [&](std::ostream& out) { out << script; });
  std::error_code ignored;
  fs::remove(files.png, ignored);
  fs::remove(files.svg, ignored);
  const fs::path log = dir / (figure.name + ".gnuplot-stderr.txt");
  const int status = runProcess(gnuplot, {figure.name + ".gp"}, directory, log.string());
  const std::string messages = readFile(log);
  fs::remove(log, ignored);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("gnuplot failed on " + files.script + " (" + describeStatus(status) + ")" +
                             (messages.empty() ? std::string() : ": " + messages));
  }
  if (!messages.empty()) throw std::runtime_error("gnuplot complained about " + files.script + ": " + messages);
  for (const std::string& image : {files.png, files.svg}) {
    if (!fs::is_regular_file(image) || fs::file_size(image) == 0) {
      throw std::runtime_error("gnuplot ran " + files.script + " but did not write " + image);
    }
  }
  return files;
}

io::TimeSeries decimate(const io::TimeSeries& series, std::size_t max_rows) {
  const std::size_t rows = series.rows();
  if (max_rows < 2 || rows <= max_rows) return series;
  const std::size_t step = (rows - 1 + max_rows - 2) / (max_rows - 1);
  io::TimeSeries out;
  out.source = series.source;
  out.names = series.names;
  out.columns.resize(series.columns.size());
  for (std::size_t c = 0; c < series.columns.size(); ++c) {
    for (std::size_t r = 0; r < rows; r += step) out.columns[c].push_back(series.columns[c][r]);
    if ((rows - 1) % step != 0) out.columns[c].push_back(series.columns[c].back());
  }
  return out;
}

}  // namespace lpvfe::report
