// The heading factor: the bearing sector of a fixed landmark (the far goal's centre) in the image,
// over camera.heading_sectors sectors, as the world computes it (Observation::heading). A landmark
// on the field's centre line keeps its place in the mirror image, so its bearing flips sign: the
// sector map k -> (H - k) mod H (CellLayout::MirrorSector over H sectors).
#include "core/agent.h"
#include "core/context/factors.h"

namespace mmrl::core::context {

int HeadingValue(const Observation& o, int /*levels*/) { return o.heading; }

int HeadingMirror(int level, int levels) { return (levels - level) % levels; }

}  // namespace mmrl::core::context
