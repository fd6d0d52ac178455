#include "gains_loading.h"

#include <iostream>

namespace lpvfe::cli {

io::GainsFile loadGains(const std::string& path, bool allow_edited, const std::string& command,
                        std::vector<std::string>* warnings) {
  io::GainsFile gains = io::readGainsFile(path, io::GainsReadOptions{allow_edited});
  for (const std::string& w : gains.load_warnings) {
    std::cerr << command << ": warning: " << w << "\n";
    if (warnings != nullptr) warnings->push_back(w);
  }
  return gains;
}

void addAllowEditedGainsFlag(CLI::App* subcommand, bool& allow_edited) {
  subcommand->add_flag("--allow-edited-gains", allow_edited,
                       "use a gains file whose content no longer matches its digest (edited after lpvfe design wrote\n"
                       "it), with a warning; its content is still checked");
}

}  // namespace lpvfe::cli
