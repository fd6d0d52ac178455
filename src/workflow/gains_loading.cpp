#include "lpvfe/workflow/gains_loading.h"

namespace lpvfe::workflow {

io::GainsFile loadGains(const std::string& path, bool allow_edited, const std::string& command, std::ostream& log,
                        std::vector<std::string>* warnings) {
  io::GainsFile gains = io::readGainsFile(path, io::GainsReadOptions{allow_edited});
  for (const std::string& w : gains.load_warnings) {
    log << command << ": warning: " << w << "\n";
    if (warnings != nullptr) warnings->push_back(w);
  }
  return gains;
}

}  // namespace lpvfe::workflow
