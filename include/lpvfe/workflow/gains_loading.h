#pragma once
// Loading a gains file the way every workflow does: checked (io/gains_file.h), an edited one refused unless
// allow_edited, and the reader's warnings (an edited file, or an old one without a digest) written to `log`
// as "<command>: warning: ..." and handed back for the run's JSON summary.
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/io/gains_file.h"

namespace lpvfe::workflow {

io::GainsFile loadGains(const std::string& path, bool allow_edited, const std::string& command, std::ostream& log,
                        std::vector<std::string>* warnings = nullptr);

}  // namespace lpvfe::workflow
