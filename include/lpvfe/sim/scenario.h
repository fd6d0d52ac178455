#pragma once
// The scenario as sim/ runs it: the data type lives in io (io/scenario.h, beside the reader that parses it)
// so that the dependency runs one way, sim -> io; these names keep sim::Scenario and its parts valid.
#include "lpvfe/io/scenario.h"

namespace lpvfe::sim {

using io::ControlLaw;
using io::ControlSpec;
using io::PlantDamperSpec;
using io::PlantModel;
using io::Scenario;
using vehicle::FaultSpec;
using vehicle::PwmSpec;
using vehicle::RoadSpec;
using vehicle::SensorSpec;

}  // namespace lpvfe::sim
