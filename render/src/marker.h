#pragma once
// The corners of a plot marker, one shape for every output of a vector scene (the SVG, the raster
// and the PDF draw the same polygon).
#include <vector>

#include "render/svg.h"

namespace render::detail {

// The corners (x y pairs, clockwise on screen) of a square, triangle or diamond marker of radius
// `r` around (cx, cy); empty for a circle.
inline std::vector<double> marker_polygon(MarkerShape shape, double cx, double cy, double r) {
  switch (shape) {
    case MarkerShape::square:
      return {cx - r, cy - r, cx + r, cy - r, cx + r, cy + r, cx - r, cy + r};
    case MarkerShape::triangle:
      return {cx, cy - r, cx + r, cy + r, cx - r, cy + r};
    case MarkerShape::diamond:
      return {cx, cy - r, cx + r, cy, cx, cy + r, cx - r, cy};
    case MarkerShape::circle:
      break;
  }
  return {};
}

}  // namespace render::detail
