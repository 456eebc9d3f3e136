#include "armap/odometry/odometry_output.hpp"

#include <cstdio>
#include <filesystem>
#include <numbers>

#include <nlohmann/json.hpp>

#include "armap/io/durable_file.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"

namespace armap::odometry {
namespace {

namespace fs = std::filesystem;

// Creates the folder and removes an earlier run's outputs (scans/ is this writer's alone); runs
// before the TUM writer (a member) opens its file. A stale trajectory.tum beside a new partial one
// would pass for this run's, and stale scans would be mapped with this run's poses.
std::string prepared_folder(const std::string& dir) {
  fs::create_directories(dir);
  for (const char* name : {kTrajectoryFile, kPartialTrajectoryFile, kSummaryFile, kMapFile}) {
    fs::remove(fs::path(dir) / name);
  }
  fs::remove_all(fs::path(dir) / "scans");
  return dir;
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string sweep_json_line(std::uint64_t index, const OdometryResult& r) {
  const auto& reg = r.registration;
  nlohmann::json j;
  j["sweep"] = index;
  j["t"] = tst_to_seconds(r.stamp_tst_us);
  j["stamp_tst_us"] = r.stamp_tst_us;
  j["health"] = to_string(r.health);
  j["flags"] = describe_flags(r.flags);
  j["lidars"] = r.lidars;
  j["redeskewed"] = r.redeskewed;
  j["points"] = r.features.points;
  j["edges"] = r.features.edges;
  j["planars"] = r.features.planars;
  j["rejected"] = {{"outlier", r.features.outliers},
                   {"depth_discontinuity", r.features.depth_discontinuities},
                   {"occluded", r.features.occluded},
                   {"invalid", r.features.invalid}};
  j["registration"] = {{"iterations", reg.iterations},           {"converged", reg.converged},
                       {"edge_matches", reg.edge_matches},       {"planar_matches", reg.planar_matches},
                       {"edge_rms_m", reg.edge_rms_m},           {"planar_rms_m", reg.planar_rms_m},
                       {"inlier_fraction", reg.inlier_fraction}, {"degenerate_directions", reg.degenerate_directions},
                       {"scan_sigma", {{"translation_m", reg.translation_sigma_m},
                                       {"translation_min_m", reg.translation_sigma_min_m},
                                       {"rotation_deg", reg.rotation_sigma_rad * 180.0 / std::numbers::pi}}}};
  j["velocity_m_s"] = vec3(r.velocity_m_s);
  j["gyro_bias_rad_s"] = vec3(r.gyro_bias_rad_s);
  j["map"] = {{"edges", r.map_edges}, {"planars", r.map_planars}};
  return j.dump();
}

OdometryOutputWriter::OdometryOutputWriter(const std::string& dir, const OutputOptions& options)
    : dir_(dir), options_(options), tum_(prepared_folder(dir) + "/" + kPartialTrajectoryFile) {
  if (options_.scan_every == 0) options_.scan_every = 1;
  if (options_.write_scans) fs::create_directories(dir + "/scans");
  jsonl_ = io::FileHandle(path("sweeps.jsonl"), io::FileHandle::Mode::kCreate);
  if (options_.write_map) map_.emplace(options_.map);
}

void OdometryOutputWriter::write(const OdometryResult& result) {
  const std::uint64_t index = tally_.sweeps();
  tum_.write({tst_to_seconds(result.stamp_tst_us), result.T_map_base});
  tum_.flush();
  const std::string line = sweep_json_line(index, result) + "\n";
  jsonl_.write(line.data(), line.size());
  jsonl_.flush();
  if (options_.write_scans && index % options_.scan_every == 0) {
    io::PointCloud cloud;
    const auto& pts = result.deskewed.points;
    cloud.points.reserve(pts.size());
    cloud.intensity.reserve(pts.size());
    cloud.ring.reserve(pts.size());
    cloud.time_s.reserve(pts.size());
    cloud.stamp_tst_us = result.stamp_tst_us;
    for (const LidarPoint& p : pts) {
      cloud.points.emplace_back(p.x, p.y, p.z);
      cloud.intensity.push_back(p.intensity);
      // Ring numbers of the second lidar follow the first's, so a scan's rings stay distinct.
      cloud.ring.push_back(static_cast<std::uint16_t>(p.ring + 16 * p.lidar_id));
      cloud.time_s.push_back(static_cast<double>(p.dt_ns) * 1e-9);
    }
    char name[32];
    std::snprintf(name, sizeof name, "/scans/%06llu.pcd", static_cast<unsigned long long>(index));
    io::write_pcd(dir_ + name, cloud);
  }
  if (map_ && result.health != Health::kLost) map_->add(result.deskewed, result.T_map_base);
  tally_.add(result);
}

std::optional<MapSummary> OdometryOutputWriter::map_summary() const {
  if (!map_) return std::nullopt;
  return MapSummary{map_->voxel_m(), map_->coarsenings(), map_->voxels(), map_->points_added(),
                    map_->points_dropped()};
}

void OdometryOutputWriter::finish(const RunInfo& run) {
  tum_.sync();
  tum_.close();
  jsonl_.sync();
  jsonl_.close();
  if (map_) io::write_ply(path(kMapFile), map_->cloud());
  io::write_file_durably(path(kSummaryFile), summary_json(run, tally_, map_summary()));
  io::rename_durably(path(kPartialTrajectoryFile), path(kTrajectoryFile));
}

}  // namespace armap::odometry
