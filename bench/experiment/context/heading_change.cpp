// The heading's change: which of the design's bearing sectors the landmark lies in at the
// decision's end. Listed after `heading`, the pair is the heading's transition h -> h' (the
// robot's own turning, which moves every egocentric cell); alone, the sector it turned to.
#include "bench/experiment/context/factors.h"
#include "sim/omni_camera.h"

namespace mmrl::bench::context {

int HeadingChangeValue(const DecisionView& decision, const ContextDesign& design) {
  return design.heading_sectors > 1 ? sim::BearingSector(decision.to.landmark_bearing.Radians(), design.heading_sectors)
                                    : 0;
}

}  // namespace mmrl::bench::context
