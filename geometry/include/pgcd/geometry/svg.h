// Pictures of the world for `pgcd-mc --svg`: a top view (x right, y up) and a side view
// (x right, z up) side by side, on one scale in metres, every footprint drawn as the outline of its
// polytope enclosure at one state, obstacles hatched grey, the witness point marked, and a caption that
// says what is shown, so the picture can be read without the model at hand.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pgcd/geometry/convex_piece.h"

namespace pgcd::geometry {

struct SvgItem {
  std::string label;                // "Arm (pre footprint of Grab)"
  std::vector<ConvexPiece> pieces;  // world coordinates
  bool obstacle = false;
};

struct SvgScene {
  std::string title;                 // first line of the caption
  std::vector<std::string> caption;  // further lines (the witness state, the VC's argument)
  std::vector<SvgItem> items;
  std::optional<Point3> mark;        // the witness point
};

// A complete SVG document.
std::string render_svg(const SvgScene& scene);

}  // namespace pgcd::geometry
