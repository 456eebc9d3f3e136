// armap-map: the offline AR mapping of a capture bundle (docs/mapping.md).
//   armap-map BUNDLE [--rig FILE] -o DIR [options]
// Odometry at full quality, submaps, verified loop closures, the global optimisation with the
// tilted lidar's mount, the IMU's mount against the lidars, the lens poses, the stable voxel map;
// writes DIR/map.ply, map.pcd, trajectory.tum, loops.json, mounts.yaml, mount_rig_fragment.yaml,
// image_poses.json, colmap/, topview.png and summary.json, shows progress per stage and ends with
// a summary table.
#include <cstdio>
#include <string>

#include "armap/tools/number_options.hpp"
#include "armap/tools/progress.hpp"
#include "armap/tools/tool_cli.hpp"
#include "map_summary.hpp"
#include "mapping_run.hpp"

namespace {

namespace tools = armap::tools;
using tools::ExitCode;

struct Options {
  tools::MappingOptions mapping;
  bool quiet = false;
};

void declare_options(CLI::App& app, Options& o) {
  tools::MappingOptions& m = o.mapping;
  app.add_option("BUNDLE", m.bundle, "a capture bundle folder (simulated, or recorded by armapd)")->required();
  app.add_option("--rig", m.sensors.rig_path, "rig file instead of the bundle manifest's");
  app.add_option("-o,--out", m.out_dir, "output folder (created): map.ply, map.pcd, trajectory.tum, loops.json, mounts.yaml, topview.png, "
                 "summary.json")
      ->required();
  tools::add_real_option(app, "--map-voxel", m.fusion.voxel_m, "stable map voxel, m (paper IV-D: 5 cm)",
                         {0.01, 1.0, false, false, "a voxel between 1 cm and 1 m"});
  tools::add_uint_option(app, "--tau", m.fusion.tau, "a voxel is kept when more than tau scans saw it (eq. 10)",
                         {0, 1000, "0 keeps every voxel a scan hit"});
  tools::add_uint_option(app, "--support-radius", m.fusion.support_radius_voxels,
                         "voxels seen by tau scans or fewer are kept when they lie on the plane of the kept voxels "
                         "within this many voxels (0: off; core/stable_map/README.md \"Surface support\")",
                         {0, 8, "0 (off) to 8 voxels"});
  tools::add_uint_option(app, "--support-passes", m.fusion.support_passes,
                         "passes of the surface support: voxels supported in one support others in the next",
                         {1, 16, "1 to 16 passes"});
  tools::add_uint_option(app, "--support-span", m.fusion.support_min_span_scans,
                         "a plane of voxels seen once or more supports when their hits span this many sweeps (0: never)",
                         {0, 1000000, "0 (never) or a number of sweeps"});
  tools::add_real_option(app, "--support-level", m.fusion.support_level_deg,
                         "a supporting plane within this of level needs no time span (people are upright; 0: every plane does)",
                         {0.0, 89.0, false, false, "0 to 89 deg"});
  app.add_flag("!--no-free-space", m.fusion.free_space,
               "no free-space evidence (rays through a voxel do not remove it): moving people stay");
  app.add_option_function<std::string>(
         "--optimisation",
         [&m](const std::string& v) {
           using tools::Optimisation;
           for (Optimisation choice : {Optimisation::kOdometry, Optimisation::kPoseGraph, Optimisation::kPointToPlane,
                                  Optimisation::kFull}) {
             if (v == tools::optimisation_name(choice)) {
               m.optimisation = choice;
               return;
             }
           }
           throw CLI::ValidationError("--optimisation", "expected odometry, pose-graph, point-to-plane or full, got " + v);
         },
         "odometry (no loops) | pose-graph | point-to-plane (pose graph + eq. 6) | full (+ the tilted lidar's mount)")
      ->default_str("full");
  tools::add_real_option(app, "--pose-weight", m.global.pose_weight,
                         "w1 of the paper's eq. 7: the weight of the pose-graph edges against the point-to-plane terms",
                         {1e-3, 1e3, false, false, "a weight between 0.001 and 1000"});
  app.add_option_function<double>(
         "--odometry-edge-sigma",
         [&m](double v) {
           if (!(v >= 1e-4 && v <= 0.1)) throw CLI::ValidationError("--odometry-edge-sigma", "expected 0.0001 .. 0.1 m per m");
           // The rotation rate keeps the defaults' ratio (1 cm and 0.001 rad per metre walked).
           m.odometry_edges.translation_sigma_per_m = v;
           m.odometry_edges.rotation_sigma_per_m_rad = v * 0.1;
         },
         "the odometry edges' translation sigma per metre walked (rotation: a tenth of it in rad)")
      ->default_str("0.01");
  app.add_option_function<std::string>(
         "--plane-pairs",
         [&m](const std::string& v) {
           if (v != "all" && v != "loops") throw CLI::ValidationError("--plane-pairs", "expected all or loops, got " + v);
           m.global.planes.consecutive_pairs = v == "all";
         },
         "point-to-plane terms between consecutive submaps and loop pairs (all, the paper's) or loop pairs only")
      ->default_str("all");
  tools::add_real_option(app, "--loop-information-scale", m.loops.information_scale,
                         "a loop edge's information is this times GICP's J^T W J (core/loop/README.md \"Information\")",
                         {1e-6, 1.0, false, false, "a scale between 1e-6 and 1"});
  tools::add_uint_option(app, "--threads", m.threads, "threads for the loops, the map and the outputs (0: one per core)",
                         {0, 64, "0 for one per core"});
  app.add_flag_callback("--no-imu-mount", [&m] { m.imu_mount = false; },
                        "keep the rig file's horizontal-lidar mount: no IMU-against-lidar estimate (trajectory in the rig's base)");
  tools::add_real_option(app, "--imu-window", m.imu_mount_params.translation_window_s,
                         "half-width of the IMU mount's second differences, s (core/global_opt/README.md \"IMU mount\")",
                         {0.2, 5.0, false, false, "seconds between 0.2 and 5"});
  app.add_flag_callback("--no-mesh", [&m] { m.mesh = false; }, "no mesh.ply and no depth maps (core/mesh)");
  tools::add_uint_option(
      app, "--mesh-depth", [&m](std::uint64_t v) { m.poisson.depth = static_cast<int>(v); }, "0",
      "Poisson octree depth (0: the smallest with 6 cm cells over the map, at most 10)", {0, 14, "0 .. 14"});
  tools::add_real_option(app, "--mesh-trim", m.poisson.max_distance_m,
                         "mesh triangles with a corner farther than this from every map point are dropped, m (0: none)",
                         {0.0, 10.0, false, false, "metres between 0 and 10"});
  app.add_flag("--mesh-linear-fit,!--no-mesh-linear-fit", m.poisson.linear_fit,
               "Poisson's iso-vertices interpolated along each edge, or at its middle (core/mesh)");
  app.add_flag("--keep-spool", m.keep_spool, "keep DIR/sweeps.spool, the de-skewed sweeps");
  app.add_flag("--allow-nominal-angles", m.sensors.allow_nominal_angles,
               "decode before the first DIFOP with the rig's nominal angles (warned)");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
}

ExitCode run(Options& o) {
  tools::ProgressReporter progress("armap-map", o.quiet);
  tools::MappingRun mapping(o.mapping, progress);
  try {
    mapping.run();
  } catch (const std::exception& e) {
    progress.finish();
    // What was done is still worth a summary: the error, the stages, the flags.
    try {
      tools::write_summary_json(o.mapping.out_dir + "/summary.json", mapping.report(), false, e.what());
    } catch (const std::exception&) {
      // The folder itself may be the problem (full disk): the error below says the original cause.
    }
    throw;
  }
  progress.finish();
  tools::print_summary_table(stdout, mapping.report(), o.mapping.out_dir);
  return ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-map",
                     "Offline mapping of a capture bundle: odometry, submaps, loop closure, global optimisation with "
                     "the lidar mount, the stable map; map.ply, map.pcd, trajectory.tum, loops.json, mounts.yaml, "
                     "topview.png, summary.json (docs/mapping.md).");
  Options o;
  declare_options(cli.app(), o);
  return cli.run(argc, argv, [&] { return run(o); });
}
