// The heading factor: which of the design's bearing sectors the landmark (the far goal's centre)
// lies in at the decision's start, the sector the heading factor of the state is (camera.
// heading_sectors, core::Observation::heading), computed at the measured number of sectors.
#include "bench/experiment/context/factors.h"

#include <algorithm>

#include "sim/omni_camera.h"

namespace mmrl::bench::context {

int HeadingLevels(const ContextDesign& design) { return std::max(1, design.heading_sectors); }

int HeadingValue(const DecisionView& decision, const ContextDesign& design) {
  return design.heading_sectors > 1
             ? sim::BearingSector(decision.from.landmark_bearing.Radians(), design.heading_sectors)
             : 0;
}

}  // namespace mmrl::bench::context
