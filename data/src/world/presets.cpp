// Named worlds and the benchmark suite. Every number here is part of the
// public benchmark definition (docs/data.md): change one and results stop
// being comparable, so add a new name instead.
#include <cmath>
#include <stdexcept>

#include "edgetrack/data/scenario.hpp"

namespace edgetrack::data {
namespace {

// Default mounts: a 2D scanner low on the front (trunks below the canopy), a
// 3D scanner on a mast (sees over the grass, into the canopy).
constexpr Pose3 kMount2D{0.9, 0.0, 0.6, 0.0, 0.0, 0.0};
constexpr Pose3 kMount3D{0.6, 0.0, 1.1, 0.0, 0.0, 0.0};

void use_sensor(Scenario& sc, SensorKind kind) {
  sc.lidar = kind == SensorKind::Lidar2D ? lms1xx() : vlp16();
  sc.sensor_pose = kind == SensorKind::Lidar2D ? kMount2D : kMount3D;
}

}  // namespace

std::vector<std::string> world_names() {
  return {"rows-straight", "rows-arc", "rows-scurve", "rows-gaps", "rows-foliage",
          "rows-noisy",    "rows-end", "rows-slope",  "indoor"};
}

Scenario make_scenario(const std::string& world, unsigned seed, std::optional<SensorKind> sensor,
                       std::optional<double> length) {
  Scenario sc;
  sc.world = world;
  sc.seed = seed;
  if (length) {
    if (!(*length >= 10.0 && *length <= 1000.0)) {
      throw std::invalid_argument("length must be in [10, 1000] m");
    }
    sc.length = *length;
  }
  const double L = sc.length;
  RowWorldConfig& r = sc.rows;
  SensorKind kind = SensorKind::Lidar2D;
  if (world == "rows-straight") {
    sc.description = "straight orchard row on the left, y_d = -1.5 m (paper's outdoor test)";
    r.shape = {{L, 0.0, 0.0}};
  } else if (world == "rows-arc") {
    sc.description = "row on an arc R = 25 m turning left (clothoid entry 5 m), row on the left";
    const double c = 1.0 / 25.0;
    r.shape = {{5.0, 0.0, c}, {std::max(1.0, L - 5.0), c, c}};
  } else if (world == "rows-scurve") {
    sc.description = "S-curve: clothoid, arc R = 20 m left, clothoid reversal, arc R = 20 m right";
    const double c = 1.0 / 20.0;
    const double a = std::max(2.0, (L - 16.0) / 2.0);
    r.shape = {{4.0, 0.0, c}, {a, c, c}, {8.0, c, -c}, {a, -c, -c}, {4.0, -c, 0.0}};
  } else if (world == "rows-gaps") {
    sc.description = "straight row with 30 % of the trees missing (gaps of several trees)";
    r.shape = {{L, 0.0, 0.0}};
    r.spacing = 2.0;
    r.missing_prob = 0.3;
  } else if (world == "rows-foliage") {
    sc.description = "heavy foliage down to 0.3 m, many overhanging branches and weeds, R = 60 m";
    const double c = -1.0 / 60.0;
    r.shape = {{4.0, 0.0, c}, {std::max(1.0, L - 4.0), c, c}};
    r.canopy_base = 0.3;
    r.canopy_height = 2.2;
    r.canopy_radius = 1.0;
    r.canopy_extinction = 4.0;
    r.branches_per_tree = 3.0;
    r.branch_length_max = 1.2;
    r.weeds_per_m = 0.8;
    r.spacing = 1.5;
  } else if (world == "rows-noisy") {
    sc.description =
        "gentle arc R = 80 m, doubled range noise, 10 % dropouts, many mixed pixels, "
        "weeds, poor odometry";
    const double c = 1.0 / 80.0;
    r.shape = {{std::max(1.0, L), c, c}};
    r.weeds_per_m = 0.6;
    sc.odometry.scale_error = 0.05;
    sc.odometry.yaw_rate_bias = 0.005;
  } else if (world == "rows-end") {
    sc.description = "straight row that ends; the robot drives 10 m on into an open headland";
    r.shape = {{L, 0.0, 0.0}};
    r.headland = 10.0;
  } else if (world == "rows-slope") {
    sc.description = "vineyard on a slope (8 % along, 4 % across), rough ground (5 cm), 3D";
    r.shape = {{5.0, 0.0, 1.0 / 40.0}, {std::max(1.0, L - 5.0), 1.0 / 40.0, 1.0 / 40.0}};
    r.ground.slope_x = 0.08;
    r.ground.slope_y = 0.04;
    r.ground.roughness = 0.05;
    r.spacing = 1.2;
    r.trunk_diameter_min = 0.05;
    r.trunk_diameter_max = 0.12;
    r.post_every = 5;
    r.canopy_base = 0.7;
    r.canopy_height = 1.2;
    r.canopy_radius = 0.45;
    r.row_spacing = 2.5;
    r.y_d = -1.2;
    kind = SensorKind::Lidar3D;
  } else if (world == "indoor") {
    sc.description =
        "paper's indoor course: box right, box left, large door, shelf legs; "
        "the side switches";
    sc.drive.initial_offset = 0.15;
    sc.drive.wobble_amplitude = 0.05;
    sc.drive.speed_min = 0.5;
    sc.drive.speed_max = 1.0;
  } else {
    std::string names;
    for (const auto& n : world_names()) names += " " + n;
    throw std::invalid_argument("unknown world '" + world + "'; known:" + names);
  }
  use_sensor(sc, sensor.value_or(kind));
  if (world == "indoor" && sc.lidar.kind == SensorKind::Lidar2D) {
    sc.sensor_pose = {0.8, 0.0, 0.4, 0.0, 0.0, 0.0};  // paper: LiDAR 0.8 m ahead of the axle
  }
  if (world == "rows-noisy") {
    sc.lidar.range_noise *= 2.0;
    sc.lidar.dropout = 0.10;
    sc.lidar.mixed_pixel_prob = 0.9;
  }
  return sc;
}

World build_world(const Scenario& sc) {
  World w = sc.world == "indoor" ? make_indoor_world(sc.indoor, sc.seed)
                                 : make_row_world(sc.rows, sc.seed, sc.world);
  w.name = sc.world;
  w.description = sc.description;
  return w;
}

std::vector<SuiteEntry> benchmark_suite() {
  const auto entry = [](const char* name, const char* world, unsigned seed, SensorKind kind,
                        double length) {
    return SuiteEntry{name, make_scenario(world, seed, kind, length)};
  };
  const auto k2 = SensorKind::Lidar2D, k3 = SensorKind::Lidar3D;
  return {
      entry("straight-2d", "rows-straight", 101, k2, 40.0),
      entry("arc-2d", "rows-arc", 102, k2, 40.0),
      entry("scurve-2d", "rows-scurve", 103, k2, 40.0),
      entry("gaps-2d", "rows-gaps", 104, k2, 40.0),
      entry("foliage-2d", "rows-foliage", 105, k2, 40.0),
      entry("noisy-2d", "rows-noisy", 106, k2, 40.0),
      entry("rowend-2d", "rows-end", 107, k2, 30.0),
      entry("indoor-2d", "indoor", 108, k2, 40.0),
      entry("arc-3d", "rows-arc", 109, k3, 30.0),
      entry("foliage-3d", "rows-foliage", 110, k3, 30.0),
      entry("slope-3d", "rows-slope", 111, k3, 30.0),
  };
}

}  // namespace edgetrack::data
