#pragma once
// Builders of synthetic worlds: orchard/vineyard tree rows and the paper's
// indoor course (Deremetz et al. 2019, section 5.2). Deterministic from a seed.
#include <string>
#include <vector>

#include "edgetrack/data/world.hpp"

namespace edgetrack::data {

struct RowWorldConfig {
  // Shape of the followed row line Γ after a straight lead-in (line, arc,
  // clothoid segments; curvature > 0 turns left).
  std::vector<PathSegment> shape{{40.0, 0.0, 0.0}};
  double lead_in = 6.0;   // m of straight row before the robot's start (trees behind it)
  double headland = 0.0;  // m of open ground past the last tree (> 0: a row end)
  control::Side side = control::Side::Left;
  double y_d = -1.5;  // m; the paper's outdoor row is on the left

  // Trees.
  double spacing = 2.5;          // m, nominal distance between trees along the row
  double spacing_jitter = 0.25;  // m, uniform +- jitter of each position
  double missing_prob = 0.05;    // probability that a tree is missing
  double trunk_diameter_min = 0.08, trunk_diameter_max = 0.22;  // m
  double lean_max = 0.0;                                        // m, reserved (trunks are vertical)
  int post_every = 10;  // a trellis post between every n-th pair of trees; 0: none
  double post_diameter = 0.10, post_height = 2.0;  // m

  // Canopy: an ellipsoidal medium per tree.
  double canopy_base = 0.55;       // m above ground where the foliage starts (a 2D scanner at
                                   // 0.6 m grazes its lower edge, as in real orchards)
  double canopy_height = 2.0;      // m, vertical extent
  double canopy_radius = 0.8;      // m, horizontal semi-axis (randomised +-20 %)
  double canopy_extinction = 2.5;  // 1/m; 0: no canopy
  double branches_per_tree = 1.0;  // mean number of overhanging branches
  double branch_length_max = 1.0;  // m, reach towards the alley

  // Vegetation near the ground.
  double grass_height = 0.25;     // m; 0: no grass band
  double grass_width = 1.0;       // m, band centred on the row line
  double grass_extinction = 6.0;  // 1/m
  double weeds_per_m = 0.3;       // tall weeds (up to 0.8 m) per metre of row

  // Other rows (spacing between row lines, m); 0 disables.
  double row_spacing = 4.0;  // the row across the alley, on the robot's far side
  bool row_behind = true;    // another row behind the followed one (seen through gaps)

  Ground ground;
};

World make_row_world(const RowWorldConfig& config, unsigned seed, std::string name = "rows");

struct IndoorConfig {
  double y_d = 1.0;           // m, |y_d| for every piece (paper: 1 m)
  double shelf_radius = 3.0;  // m, circle of shelf legs
  int shelf_legs = 13;
  double leg_diameter = 0.04;  // m
};

// Box on the right, box on the left, a large door in a block whose corner the
// robot rounds, then shelf legs on a circle; walls around. The side switches.
World make_indoor_world(const IndoorConfig& config, unsigned seed);

}  // namespace edgetrack::data
