#include "armap/mapping/ar_map_index.hpp"

namespace armap::mapping {

nlohmann::json ar_map_document(const ArMapIndex& x) {
  nlohmann::json files = nlohmann::json::array();
  for (const ArMapFile& f : x.files) files.push_back({{"path", f.path}, {"what", f.what}});
  nlohmann::json images = nlohmann::json::array();
  for (const ArMapImage& i : x.images) {
    const LensPose& p = *i.pose;
    const Eigen::Quaterniond& q = p.T_map_cam.rotation();
    const Eigen::Vector3d& t = p.T_map_cam.translation();
    nlohmann::json j = {{"capture_id", p.capture_id},
                        {"lens", p.lens},
                        {"lens_id", p.lens_id},
                        {"tst_us", p.tst_us},
                        {"T_map_cam", {{"q_xyzw", {q.x(), q.y(), q.z(), q.w()}}, {"t_m", {t.x(), t.y(), t.z()}}}}};
    j["image"] = i.image.empty() ? nlohmann::json(nullptr) : nlohmann::json(i.image);
    j["depth"] = i.depth.empty() ? nlohmann::json(nullptr) : nlohmann::json(i.depth);
    images.push_back(j);
  }
  return {{"format", "armap-ar-map"},
          {"format_version", 1},
          {"written_by", x.version},
          {"bundle", x.bundle},
          {"rig", x.rig},
          {"frames",
           {{"map", "the frame of map.ply, mesh.ply, trajectory.tum and every T_map_cam: the odometry's world, "
                    "origin and heading at the walk's first sweep; metres"},
            {"base", "trajectory.tum's poses are T_map_base with base = the IMU's frame (rig.yaml's base corrected "
                     "by the IMU mount estimate: mounts.yaml)"},
            {"lens", "T_map_cam: the lens's optical frame (z forward, x right, y down) in the map frame; the "
                     "lens model is rig.yaml's Kannala-Brandt, scaled to the image's size"}}},
          {"units",
           {{"length", "m"},
            {"depth", "mm, 16-bit PNG, 0 = no surface"},
            {"time", "TST: trajectory.tum in seconds, tst_us in microseconds"}}},
          {"depth_convention", "ray range: the distance from the lens's projection centre along the pixel's ray "
                               "(not z-depth), as the simulator's ground_truth/depth/"},
          {"files", files},
          {"images", images}};
}

}  // namespace armap::mapping
