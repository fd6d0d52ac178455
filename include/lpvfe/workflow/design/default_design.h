#pragma once
// The LPV observer a run uses when it is given no gains file (design side, GPL: it synthesises): the banded
// design with the built-in defaults (lpv/default_design.h) for the request's vehicle, sample time and road
// model (workflow/simulate.h, DefaultDesignRequest), verified. std::runtime_error if it cannot be made or
// fails its verification.
#include "lpvfe/io/gains_file.h"
#include "lpvfe/workflow/simulate.h"

namespace lpvfe::workflow {

io::GainsFile defaultDesign(const DefaultDesignRequest& request);

}  // namespace lpvfe::workflow
