// The offline mapping of one capture bundle, stage by stage (docs/mapping.md):
//   odometry   the bundle decoded and registered sweep by sweep (armap_bundle_odometry); each
//              de-skewed sweep goes to the submap builder and to a scratch spool on disk
//   loops      loop candidates between submaps registered and verified (core/loop), pairwise
//              consistency; loops.json
//   optimise   pose graph + point-to-plane + the tilted lidar's mount in Ceres (core/global_opt)
//   imu mount  where the IMU (the base frame) sits against the horizontal lidar, from the gyro and
//              accelerometer along the optimised trajectory (core/global_opt imu_mount); the
//              trajectory and both lidars' mounts are then given in the IMU's frame
//   images     every capture's lens poses at its shutter (core/mapping lens_poses): image_poses.json
//   map        every sweep from the spool at its final pose into the stable map (core/stable_map),
//              with its rays' origins for the free-space evidence; normals and counts
//   outputs    map.ply, map.pcd, trajectory.tum, topview.png, summary.json; colmap/ (the lens poses and
//              the map as a COLMAP text model) when there are lens poses
// The front end (main.cpp) owns the arguments, the progress display and the printed table.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "armap/bundle_input/sensor_input.hpp"
#include "armap/global_opt/edges.hpp"
#include "armap/global_opt/global_optimizer.hpp"
#include "armap/io/jpeg.hpp"
#include "armap/io/point_cloud.hpp"
#include "armap/mapping/ar_map_index.hpp"
#include "armap/mesh/poisson_mesh.hpp"
#include "armap/global_opt/imu_mount.hpp"
#include "armap/loop/verifier.hpp"
#include "armap/mapping/lens_poses.hpp"
#include "armap/mapping/map_cloud.hpp"
#include "armap/odometry/odometry_params.hpp"
#include "armap/odometry/odometry_result.hpp"
#include "armap/stable_map/map_fusion.hpp"
#include "armap/submap/submap.hpp"
#include "armap/submap/submap_builder.hpp"
#include "armap/tools/progress.hpp"
#include "armap/types/pose.hpp"
#include "incremental_loops.hpp"
#include "stage_clock.hpp"

namespace armap::tools {

// How far the optimisation goes: the variants of the paper's figure 7, for comparisons on one bundle.
enum class Optimisation { kOdometry, kPoseGraph, kPointToPlane, kFull };
const char* optimisation_name(Optimisation o);  // "odometry", "pose-graph", "point-to-plane", "full"

struct MappingOptions {
  std::string bundle, out_dir;
  bundle_input::SensorInputOptions sensors;
  odometry::OdometryParams odometry;
  submap::SubmapParams submaps;
  stable_map::FusionParams fusion;
  stable_map::NormalParams normals;
  Optimisation optimisation = Optimisation::kFull;
  loop::VerifierParams loops;
  global_opt::GlobalOptParams global;
  global_opt::OdometryEdgeParams odometry_edges;  // the odometry edges' sigma per metre walked
  bool imu_mount = true;  // estimate the IMU's mount against the horizontal lidar and apply it
  global_opt::ImuMountParams imu_mount_params;
  bool mesh = true;         // mesh.ply from the map, and the lens images' depth maps from it
  mesh::PoissonParams poisson;
  bool keep_spool = false;  // keep DIR/sweeps.spool (the de-skewed sweeps) after the run
  unsigned threads = 0;     // for the loops, the map and the outputs; 0: one per core
};

// What the run found, for summary.json and the table.
struct MappingReport {
  std::string input;
  std::uint64_t sweeps = 0;
  double duration_s = 0, path_m = 0;
  std::uint64_t tracking = 0, degraded = 0, lost = 0;
  std::uint64_t sweeps_missing_a_lidar = 0;  // fewer lidars than the rig has (one silent for a stretch)
  std::uint64_t longest_lidar_gap = 0;       // consecutive such sweeps: the walk's edges miss one at times
  std::size_t rig_lidars = 0;
  std::size_t submaps = 0;
  std::string optimisation;
  std::size_t loop_candidates = 0, loops_accepted = 0;
  std::vector<std::pair<std::string, std::size_t>> loop_verdicts;  // verdict name, count
  std::string mount_calibration_online;  // the odometry's own (armap-odom's) decision
  Pose3d online_mount_correction;
  std::optional<global_opt::MountEstimate> mount;  // the optimisation's, when estimated
  std::string mount_lidar_id;
  // The IMU against the horizontal lidar: the estimate when there is one, and whether the
  // trajectory and mounts were moved by it (imu_mount_why says why not).
  std::optional<global_opt::ImuMountEstimate> imu_mount;
  bool imu_mount_applied = false;
  std::string imu_mount_why;
  std::size_t captures = 0, image_poses = 0;
  std::vector<std::string> captures_skipped;  // why a capture got no lens pose
  std::string images_why;  // why the AR Map has no lens images at all (no captures, none with images)
  global_opt::SolveStats pose_graph;
  std::vector<global_opt::SolveStats> point_to_plane;
  std::size_t map_points = 0, map_points_without_normal = 0;
  std::size_t fused_points = 0, rays_cast = 0;
  std::size_t map_points_by_support = 0;  // seen by tau scans or fewer, output for their surface support
  double support_s = 0;  // wall seconds of the map stage spent merging the partitions and deciding the support
  stable_map::SupportReport support;  // what the surface support did, and the floor it found under the walk
  std::uint64_t spool_bytes = 0;
  std::size_t held_sweeps = 0;  // most sweeps held while the odometry decided the mount
  std::string spool_damage;
  std::vector<std::string> notices;  // the input's warnings (truncated tail, nominal angles, clock)
  std::vector<std::string> flags;    // what a reader of the map must know ("no_imu", "lidar_gap", ...)
  std::vector<StageTime> stages;
  double peak_rss_mb = 0;
  std::vector<std::string> outputs;  // files written, relative to the output folder
  // The mesh (absent: mesh_why says why) and the depth maps.
  std::optional<mesh::PoissonReport> mesh;
  std::size_t mesh_vertices = 0, mesh_triangles = 0;
  std::string mesh_why;
  std::size_t depth_maps = 0, lens_images = 0;
  std::vector<std::string> depth_skipped;  // one sentence per lens image without a depth map
};

class MappingRun {
 public:
  MappingRun(MappingOptions options, ProgressReporter& progress);
  // Runs every stage; std::runtime_error / io::IoError with a message naming the input on failure
  // (the report then holds what was done).
  void run();
  const MappingReport& report() const { return report_; }

 private:
  void odometry_stage();
  void loop_stage();
  static gicp::PreprocessParams loop_preprocess();  // the loop registration's 0.2 m voxels
  void optimise_stage();
  void imu_mount_stage();
  void write_mount_files();
  void image_stage();
  std::vector<Pose3d> poses_in_imu_frame() const;
  void write_colmap_model(const std::vector<Eigen::Vector3f>& points);
  void map_stage();
  // Splits [0, n) into chunks for the core libraries' RangeRunner seams, run on workers_ threads.
  stable_map::RangeRunner on_every_core() const;
  void write_outputs();
  void mesh_stage(const io::PointCloud& cloud);
  void depth_stage();
  void write_ar_map_index();
  std::string out(const std::string& name) const { return options_.out_dir + "/" + name; }
  void add_flag(const std::string& flag);

  MappingOptions options_;
  ProgressReporter& progress_;
  unsigned workers_;
  StageClock clock_;
  MappingReport report_;
  std::vector<Eigen::Vector3d> lidar_in_base_;
  // Per sweep, in order.
  std::vector<TstUs> stamps_;
  std::vector<Pose3d> odometry_poses_, final_poses_;
  std::vector<submap::Submap> submaps_;
  std::vector<loop::LoopResult> loops_;
  std::unique_ptr<IncrementalLoops> incremental_loops_;  // from the odometry stage to the loop stage
  std::vector<Pose3d> T_map_submap_;  // optimised
  // The rig's lidar 0 is the horizontal one (the mount's reference), lidar 1 the tilted one.
  static constexpr std::uint8_t kReferenceLidar = 0;
  static constexpr std::uint8_t kTiltedLidar = 1;
  Pose3d T_base_tilted_used_;         // the tilted lidar's mount in the spooled sweeps
  std::string reference_lidar_id_;    // the horizontal lidar (rig lidar 0), the mount's reference
  Pose3d T_base_reference_;
  std::vector<stable_map::MapPoint> map_;
  std::vector<ImuSample> imu_;              // every IMU sample the odometry was given, for the IMU's mount
  std::vector<CaptureEvent> captures_;      // the bundle's captures, for the lens poses
  config::CameraConfig camera_;             // the rig's camera: the lens mounts
  std::vector<mapping::LensPose> lens_poses_;  // image_stage's, for the COLMAP model
  // Each lens pose's image as its JPEG headers say (image_stage reads them once, for the COLMAP
  // cameras and the depth maps): its size, or why there is none.
  struct LensImage {
    std::optional<io::JpegSize> size;
    std::string why_not;  // empty when the capture lists no image for the lens
  };
  std::vector<LensImage> lens_images_;
  Pose3d base_correction_;                  // C: the IMU's frame in the trajectory's base (identity unless applied)
  mesh::TriangleMesh mesh_;                 // mesh_stage's, for the depth maps
  std::vector<mapping::ArMapImage> ar_images_;  // depth_stage's: each lens pose's image and depth map
  std::string rig_yaml_;                    // the rig the run used, written as rig.yaml
};

}  // namespace armap::tools
