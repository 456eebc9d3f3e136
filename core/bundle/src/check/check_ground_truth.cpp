// ground_truth/ of a simulated bundle: a TUM trajectory at >= 200 Hz covering the session, a
// binary PLY map, the true extrinsics in the rig schema, and the moving objects' tracks.
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"
#include "check_context.hpp"

namespace armap::bundle::check {
namespace {

void check_trajectory(CheckContext& ctx) {
  std::vector<io::TumPose> poses;
  try {
    poses = io::read_tum(ctx.path(kGtTrajectory));
  } catch (const std::exception& e) {
    ctx.report.error("gt-trajectory", e.what());
    return;
  }
  if (poses.size() < 2) {
    ctx.report.error("gt-trajectory", "ground_truth/trajectory.tum holds fewer than two poses");
    return;
  }
  std::vector<double> dts;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double dt = poses[i].t_s - poses[i - 1].t_s;
    if (!(dt > 0)) {
      ctx.report.error("gt-trajectory",
                       "ground_truth/trajectory.tum: time does not increase at line " + std::to_string(i + 1));
      return;
    }
    dts.push_back(dt);
  }
  std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
  const double rate = 1.0 / dts[dts.size() / 2];
  char buf[96];
  std::snprintf(buf, sizeof buf, "%zu poses at %.0f Hz over %.1f s", poses.size(), rate,
                poses.back().t_s - poses.front().t_s);
  ctx.report.figure("truth trajectory", buf);
  if (rate < 199.0)
    ctx.report.error("gt-trajectory",
                     std::string("ground_truth/trajectory.tum: ") + buf + ", the format asks for 200 Hz or better");
  if (ctx.last_pps_tst_us > 0) {
    const double t0 = tst_to_seconds(ctx.first_pps_tst_us), t1 = tst_to_seconds(ctx.last_pps_tst_us);
    if (poses.front().t_s > t0 || poses.back().t_s < t1) {
      ctx.report.error("gt-trajectory", "ground_truth/trajectory.tum does not cover the time server's PPS span");
    }
  }
}

void check_map(CheckContext& ctx) {
  try {
    {
      std::ifstream in(ctx.path(kGtMap), std::ios::binary);
      std::string magic, format;
      std::getline(in, magic);
      std::getline(in, format);
      if (format.rfind("format binary", 0) != 0) ctx.report.error("gt-map", "ground_truth/map.ply is not a binary PLY");
    }
    const io::PointCloud map = io::read_ply(ctx.path(kGtMap));
    if (map.points.empty()) ctx.report.error("gt-map", "ground_truth/map.ply has no points");
    std::string figure = std::to_string(map.points.size()) + " points" + (map.normals.empty() ? "" : " with normals");
    ctx.report.figure("truth map", figure);
    ctx.streams[kGtMap].records = map.points.size();
  } catch (const std::exception& e) {
    ctx.report.error("gt-map", e.what());
  }
}

void check_extrinsics(CheckContext& ctx) {
  try {
    const config::RigConfig truth = config::load_rig_config(ctx.path(kGtExtrinsics));
    if (truth.lidars.size() != ctx.rig.lidars.size()) {
      ctx.report.error("gt-extrinsics",
                       "ground_truth/extrinsics.yaml describes a different number of lidars than the rig");
      return;
    }
    for (std::size_t i = 0; i < truth.lidars.size(); ++i) {
      const Pose3d d = ctx.rig.lidars[i].T_base_lidar.inverse() * truth.lidars[i].T_base_lidar;
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.1f mm, %.3f deg from nominal", d.translation().norm() * 1e3,
                    so3_log(d.rotation()).norm() * 180.0 / std::numbers::pi);
      ctx.report.figure("truth " + truth.lidars[i].id, buf);
    }
  } catch (const std::exception& e) {
    ctx.report.error("gt-extrinsics", e.what());
  }
}

void check_dynamic(CheckContext& ctx) {
  std::ifstream in(ctx.path(kGtDynamic));
  if (!in) {
    ctx.report.error("gt-dynamic", "ground_truth/dynamic.jsonl is missing");
    return;
  }
  std::string line;
  std::uint64_t n = 0, samples = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      if (!j.contains("id") || !j.contains("shape") || !j.contains("track") || !j["track"].is_array()) {
        ctx.report.error("gt-dynamic",
                         "ground_truth/dynamic.jsonl:" + std::to_string(n) + ": expected id, shape and track");
        continue;
      }
      samples += j["track"].size();
    } catch (const std::exception& e) {
      ctx.report.error("gt-dynamic", "ground_truth/dynamic.jsonl:" + std::to_string(n) + ": " + e.what());
    }
  }
  ctx.streams[kGtDynamic].records = n;
  ctx.report.figure("truth moving objects", fmt_count(n) + " (" + fmt_count(samples) + " track samples)");
}

}  // namespace

void check_ground_truth(CheckContext& ctx) {
  namespace fs = std::filesystem;
  if (fs::exists(ctx.path(kGtTrajectory))) {
    check_trajectory(ctx);
  } else {
    ctx.report.error("gt-trajectory", "ground_truth/ exists but trajectory.tum is missing");
  }
  if (fs::exists(ctx.path(kGtMap))) check_map(ctx);
  if (fs::exists(ctx.path(kGtExtrinsics))) {
    check_extrinsics(ctx);
  } else {
    ctx.report.error("gt-extrinsics", "ground_truth/extrinsics.yaml is missing");
  }
  check_dynamic(ctx);
}

}  // namespace armap::bundle::check
