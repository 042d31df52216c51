#pragma once
// A synthetic world: convex primitives (solid or a partly penetrable medium),
// a ground height field and the true edge Γ that a tracker should find.
// Frames: `world` (REP-103: x forward at the start, y left, z up), metres.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "edgetrack/control/types.hpp"
#include "edgetrack/data/path.hpp"

namespace edgetrack::data {

// Every shape is convex, so a ray meets it on one interval [t_in, t_out]; that
// is all the ray caster needs for both solids and media.
enum class ShapeKind {
  Cylinder,   // vertical: centre (a.x, a.y), radius, z from a.z to b.z
  Box,        // vertical prism: centre a.xy, half sizes half.xy, yaw, z from a.z to b.z
  Capsule,    // segment a-b with radius (branches)
  Ellipsoid,  // centre a, semi-axes half (canopy, foliage)
};

enum class Material { Trunk, Post, Canopy, Branch, Grass, Wall, Box, Leg };

struct Primitive {
  ShapeKind kind = ShapeKind::Cylinder;
  Material material = Material::Trunk;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double yaw = 0.0;
  // 1/m. 0: a solid surface (hit at entry). > 0: a medium; the free path of a
  // beam inside it is exponential with this rate (Beer-Lambert), so hits
  // spread through the volume and some beams pass through.
  double extinction = 0.0;
};

// z = z0 + slope_x x + slope_y y + roughness; roughness is a fixed sum of
// sinusoids (amplitude m, wavelengths 0.7-5 m), deterministic from `seed`.
struct Ground {
  double z0 = 0.0;
  double slope_x = 0.0;    // dz/dx
  double slope_y = 0.0;    // dz/dy
  double roughness = 0.0;  // m, amplitude; 0: an exact plane
  unsigned seed = 0;
  double height(double x, double y) const;
  Eigen::Vector2d gradient(double x, double y) const;
};

// One stretch of the followed structure. Γ is oriented in the direction of
// travel; s_offset maps this piece's arc length to the dataset's s.
struct EdgePiece {
  Path2 edge;
  control::Side side = control::Side::Left;
  double y_d = -1.5;         // m, signed (y_d > 0 <=> structure on the right)
  double s_offset = 0.0;     // m, dataset s = s_offset + arc length on `edge`
  double route_start = 0.0;  // m along World::route where this piece becomes active
};

struct World {
  std::string name;
  std::string description;
  std::vector<Primitive> primitives;
  Ground ground;
  std::vector<EdgePiece> pieces;  // >= 1; more than one: the side switches
  Path2 route;                    // nominal robot path (already at y_d from Γ)
  double route_start = 0.0;       // m along `route` where the robot starts
  double route_end = 0.0;         // m along `route` where the robot stops
};

// The piece active at route distance d: the last one with route_start <= d.
const EdgePiece& active_piece(const World& world, double route_distance);

const char* to_string(Material m);

}  // namespace edgetrack::data
