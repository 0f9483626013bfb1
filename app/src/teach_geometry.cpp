#include "ilc/experiment/teach_geometry.hpp"

namespace ilc::experiment {

TeachGeometry builtin_teach_geometry() { return TeachGeometry{251, 0.02, SensorGeometry{}}; }

}  // namespace ilc::experiment
