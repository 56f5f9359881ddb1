// The state factors of the opponent model's context (core/context.h): each factor's functions are
// in their own file here, and its row in core/context.cpp's table.
#pragma once

namespace mmrl::core {
struct Observation;
}

namespace mmrl::core::context {

// heading.cpp: the landmark's bearing sector (camera.heading_sectors), Observation::heading.
int HeadingValue(const Observation& o, int levels);
int HeadingMirror(int level, int levels);

}  // namespace mmrl::core::context
