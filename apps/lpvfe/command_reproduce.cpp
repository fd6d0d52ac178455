// lpvfe reproduce [--out DIR] [--quick] [--json]: every figure and table of the paper from one command
// (workflow/design/reproduce.h): the stages a user would type, their JSON summaries and logs, the figures and
// an HTML page whose every number is read from those summaries. DIR appears complete or not at all.
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/design/reproduce.h"

namespace lpvfe::cli {

void registerReproduce(CLI::App& app) {
  static workflow::ReproduceOptions options;
  static bool json = false;
  auto* sub = app.add_subcommand("reproduce", "Every figure and table of the paper: plots, data and an HTML report");
  sub->add_option("--out", options.out, "output directory (replaced as a whole at the end)")->capture_default_str();
  sub->add_flag("--quick", options.quick, "shortened scenarios and a coarse verification grid: a fast look");
  sub->add_flag("--json", json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] {
    return guarded("reproduce", &json, [] {
      const io::Json run = workflow::reproduce(options, std::cerr);
      if (json) std::cout << io::toJsonLine(run) << "\n";
      return 0;
    });
  });
}

}  // namespace lpvfe::cli
