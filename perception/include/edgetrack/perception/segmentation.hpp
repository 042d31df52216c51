#pragma once
// Segmentation stages (ARCHITECTURE.md data flow): ground removal (3D),
// Euclidean clustering, and a structure model per cluster. PCL stays in the
// .cpp files; these functions take and return Eigen types.
#include <vector>

#include <Eigen/Core>

namespace edgetrack::perception {

struct GroundConfig {
  // RANSAC plane inlier distance, m. Larger tolerates rough ground but eats
  // the bottom of trunks. Cost ~ iterations x points.
  double distance = 0.08;
  int iterations = 100;
  // The plane's normal may tilt this much from base z (slopes), deg.
  double max_slope_deg = 25.0;
  // Points are downsampled to this voxel before RANSAC (cost), m.
  double voxel = 0.15;
  // ...and at most this many of them (evenly strided) go to RANSAC: its cost
  // ~ iterations x points (a VLP-16 scan thins to ~10 k voxels: ground
  // 22 -> 10 M instructions per scan). 0: all.
  int max_points = 2000;
  // Kept: points between these heights above the plane, m: the trunk zone,
  // above the grass (the suite's is at most 0.3 m) and below the bulk of
  // the canopy. A band reaching into the canopy (it was 0.25-1.1 m) makes
  // every tree's cluster a blob of canopy hits around a small trunk: the
  // RANSAC circle then finds no consensus and the Kasa or centroid fallback
  // puts the centre 10-25 cm off, towards the robot (slope-3d 19 -> 3.7 cm
  // with this band, docs/perception.md).
  double band_min = 0.35;
  double band_max = 0.8;
};

struct GroundResult {
  bool found = false;
  Eigen::Vector4d plane = Eigen::Vector4d(0, 0, 1, 0);  // n.p + d = 0, n up
  std::vector<Eigen::Vector3f> kept;                     // points in the band
};

// points in the base frame (z up). When no plane is found (too few points,
// or only steep planes), the points are kept by their base-frame height.
GroundResult remove_ground(const std::vector<Eigen::Vector3f>& points, const GroundConfig& config = {});

struct ClusterConfig {
  double tolerance = 0.25;  // m; must stay below the gap between trunks and a row's far side
  // m: the map's occupied voxels are merged into horizontal cells of this
  // size (one point per cell) before clustering; models still fit the raw
  // points. Cost of clustering ~ cells: halving the cell doubles it or more.
  // 0 or below the map resolution: one point per voxel column (no merging).
  // A cell that is not a multiple of the resolution aliases (1 to 4 columns
  // per cell), which moves trunk centres: measured worse on the suite.
  double cell = 0.0;
  int min_points = 3;
  int max_points = 100000;
  // A thin post or shelf leg (4 cm) fills one or two voxel columns, fewer
  // than min_points: such a cluster is kept when it is compact (within
  // post_max_extent) and its columns hold at least post_min_support raw
  // points (a solid return scan after scan, not a stray hit). 0: never (the
  // default: on tree rows it also keeps weeds and stray voxels, gaps-2d
  // 2.11 -> 2.35 cm; config/perception-indoor.yaml sets 8).
  int post_min_support = 0;
  double post_max_extent = 0.15;  // m
  // PCL's FLANN kd-tree as the search structure instead of the grid: the
  // same clusters, several times the cost (the naive baseline of
  // bench_perception keeps it).
  bool kd_tree = false;
};

// 2D Euclidean clusters (PCL, over a grid search; kd_tree: FLANN). Returns indices into `points`.
// `support`: raw points behind each point (for the post rule), optional.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector2d>& points,
                                                 const ClusterConfig& config = {},
                                                 const std::vector<int>* support = nullptr);

struct ModelConfig {
  double trunk_max_extent = 1.0;    // m: a cluster longer than this may be a segment...
  double segment_max_thickness_ratio = 0.2;  // ...if its width / length (std) is below this
  double radius_min = 0.02;         // m, RANSAC circle radius range
  double radius_max = 0.3;
  double canopy_radius_max = 1.2;   // m, largest arc taken as a canopy around a trunk
  double circle_threshold = 0.02;   // m, circle inlier distance
  // Iterations of the Tukey-reweighted Kasa fit of a blob no RANSAC circle
  // explains (a canopy disc cut by the scan plane, a weed merged into it):
  // points far off the fitted circle (the weed) lose their weight. 0: plain
  // Kasa, the default: 5 improved most 2D rows but moved selection episodes
  // (scurve-2d y RMS 4.97 -> 6.39 cm; docs/perception.md).
  int canopy_robust_iterations = 0;
  double canopy_robust_max_radius = 0.3;  // m: larger blobs (dense foliage, one-sided arcs) keep plain Kasa
  // deg; > 0: the canopy circle is refitted (Kasa) through the outermost
  // point of each sector (360 / this, rounded up, sectors: at most this
  // wide) around the first centre, twice:
  // beams enter a canopy before they hit, so a blob of hits is a crescent
  // thicker than the canopy's rim, and a circle through all of it comes out
  // too small and too near the sensor (foliage-2d: radius 0.55 m for 0.69,
  // centres 8-11 cm towards the robot beside it; through the rim 0.68 m,
  // 6-7 cm). 2D sensors only: a 3D band stacks canopy sections of different
  // radii (EdgeTracker turns it off there). 0: off. On by default since
  // session 16, with the consensus's tie rule and fallback gate
  // (ValidityConfig): alone it moved ring centres by ~1 cm, which flipped
  // near ties of the consensus towards weeds (rows-end seed 2: valid 0.61
  // -> 2.54 m past the last tree; docs/perception.md, "Session 15" and
  // "Session 16").
  double canopy_envelope_bin_deg = 20.0;
  // m: only blobs whose first circle is at least this large (0.3: dense
  // canopies, not a thin canopy's 0.2 m ring round its trunk).
  double canopy_envelope_min_radius = 0.0;
  // m; > 0 and heights given (3D): a canopy blob's circle is one centre
  // shared by horizontal slices this tall, each with its own radius.
  double canopy_slice_3d = 0.0;
  double line_threshold = 0.05;     // m, line inlier distance
  // Fraction of a long thin cluster's points within line_threshold of its
  // RANSAC line for it to be a segment; below, it is fitted as a blob (a
  // circle round the trunks behind it, or its centroid pushed back).
  // Canopies merged into one cluster have a long, thin, wavy near face: as
  // a segment, its edge points lay 0.3 m towards the robot (foliage-2d
  // 11.47 -> 8.97 cm, max 46.8 -> 19.0 cm; docs/perception.md "Session
  // 17"). Walls and boxes are straight to the range noise; at 0.6 a real
  // wall's scans moved by 0.4 deg. 0: every long thin cluster is a segment.
  // 2D sensors only: in 3D the band's merged canopy bases are nearer the
  // row as faces (EdgeTracker sets 0 there).
  double segment_min_inliers = 0.5;
  double segment_sample = 0.15;     // m between edge points along a segment
  // Corners. A cluster longer than trunk_max_extent and too thick for one
  // segment (a box's face and its side, a wall round a corner: an L or a U) is
  // split by sequential RANSAC lines (PCL) into straight segments, ends
  // meeting at a corner snapped together. Taken only when the segments hold
  // split_min_explained of the points, so a blob of canopy stays a trunk.
  // Cost: up to split_max_segments RANSAC runs on the cluster (<= 300 points).
  int split_max_segments = 4;          // 0 disables the split
  double split_min_length = 0.8;       // m: a shorter run is not a face (0.4 cut trunks with branches on foliage-2d)
  double split_max_gap = 0.3;          // m along a line that breaks it into two runs
  double split_min_explained = 0.8;    // fraction of the cluster's points
};

struct StructureModel {
  enum class Kind { Trunk, Segment };
  Kind kind = Kind::Trunk;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // trunk centre
  double radius = 0.0;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // segment ends
  std::vector<Eigen::Vector2d> edge_points;          // what the edge fit uses
  int support = 0;                                   // points of the cluster
  bool circle_fitted = false;  // false: too few points, centre = centroid pushed back by the radius prior
};

// One model per cluster. A LiDAR sees only the near half of a trunk, so its
// centroid is biased towards the sensor: a RANSAC circle recovers the centre.
StructureModel fit_structure(const std::vector<Eigen::Vector2d>& cluster, const Eigen::Vector2d& sensor,
                             const ModelConfig& config = {});

// The models of one cluster: several segments when it is made of straight
// faces meeting at corners (split above), else the one of fit_structure.
// `heights` (3D sensors, optional): one per point, m, for canopy_slice_3d.
std::vector<StructureModel> fit_structures(const std::vector<Eigen::Vector2d>& cluster,
                                           const Eigen::Vector2d& sensor,
                                           const ModelConfig& config = {},
                                           const std::vector<double>* heights = nullptr);

}  // namespace edgetrack::perception
