#include "armap/odometry/odometry_output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "armap/io/pcd.hpp"

namespace armap::odometry {
namespace {

std::runtime_error io_error(const std::string& path, const char* what) {
  return std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
}

// The folder must exist before the TUM writer (a member) opens its file.
std::string created_tum_path(const std::string& dir) {
  std::filesystem::create_directories(dir);
  return dir + "/trajectory.tum";
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string sweep_json_line(std::uint64_t index, const OdometryResult& r) {
  const auto& reg = r.registration;
  nlohmann::json j;
  j["sweep"] = index;
  j["t"] = static_cast<double>(r.stamp_tst_us) * 1e-6;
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
                                       {"rotation_deg", reg.rotation_sigma_rad * 180.0 / 3.141592653589793}}}};
  j["velocity_m_s"] = vec3(r.velocity_m_s);
  j["gyro_bias_rad_s"] = vec3(r.gyro_bias_rad_s);
  j["map"] = {{"edges", r.map_edges}, {"planars", r.map_planars}};
  return j.dump();
}

OdometryOutputWriter::OdometryOutputWriter(const std::string& dir, const OutputOptions& options)
    : dir_(dir), options_(options), tum_(created_tum_path(dir)) {
  if (options_.scan_every == 0) options_.scan_every = 1;
  if (options_.write_scans) std::filesystem::create_directories(dir + "/scans");
  const std::string path = dir + "/sweeps.jsonl";
  jsonl_ = std::fopen(path.c_str(), "w");
  if (jsonl_ == nullptr) throw io_error(path, "cannot create");
}

OdometryOutputWriter::~OdometryOutputWriter() {
  if (jsonl_ != nullptr) std::fclose(jsonl_);
}

void OdometryOutputWriter::write(const OdometryResult& result) {
  tum_.write({static_cast<double>(result.stamp_tst_us) * 1e-6, result.T_map_base});
  tum_.flush();
  const std::string line = sweep_json_line(sweeps_, result) + "\n";
  if (std::fwrite(line.data(), 1, line.size(), jsonl_) != line.size() || std::fflush(jsonl_) != 0) {
    throw io_error(dir_ + "/sweeps.jsonl", "write failed");
  }
  if (options_.write_scans && sweeps_ % options_.scan_every == 0) {
    io::PointCloud cloud;
    const auto& pts = result.deskewed.points;
    cloud.points.reserve(pts.size());
    cloud.intensity.reserve(pts.size());
    cloud.ring.reserve(pts.size());
    cloud.time_s.reserve(pts.size());
    for (const LidarPoint& p : pts) {
      cloud.points.emplace_back(p.x, p.y, p.z);
      cloud.intensity.push_back(p.intensity);
      // Ring numbers of the second lidar follow the first's, so a scan's rings stay distinct.
      cloud.ring.push_back(static_cast<std::uint16_t>(p.ring + 16 * p.lidar_id));
      cloud.time_s.push_back(static_cast<double>(p.dt_ns) * 1e-9);
    }
    char name[32];
    std::snprintf(name, sizeof name, "/scans/%06llu.pcd", static_cast<unsigned long long>(sweeps_));
    io::write_pcd(dir_ + name, cloud);
  }
  ++sweeps_;
}

void OdometryOutputWriter::close() {
  tum_.sync();
  tum_.close();
  if (jsonl_ != nullptr) {
    const int fd = fileno(jsonl_);
    std::fflush(jsonl_);
    ::fsync(fd);
    std::fclose(jsonl_);
    jsonl_ = nullptr;
  }
}

}  // namespace armap::odometry
