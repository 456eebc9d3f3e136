#include "map_summary.hpp"

#include "armap/io/durable_file.hpp"
#include "armap/tools/json_output.hpp"

namespace armap::tools {

nlohmann::json summary_json(const MappingReport& r, bool complete, const std::string& error) {
  nlohmann::json j = json_document("armap-map");
  j["complete"] = complete;
  if (!error.empty()) j["error"] = error;
  j["input"] = r.input;
  j["flags"] = r.flags;
  j["notices"] = r.notices;
  j["sweeps"] = {{"count", r.sweeps},
                 {"duration_s", r.duration_s},
                 {"path_m", r.path_m},
                 {"tracking", r.tracking},
                 {"degraded", r.degraded},
                 {"lost", r.lost},
                 {"missing_a_lidar", r.sweeps_missing_a_lidar},
                 {"longest_lidar_gap", r.longest_lidar_gap},
                 {"rig_lidars", r.rig_lidars}};
  j["submaps"] = r.submaps;
  j["optimisation"] = r.optimisation;
  nlohmann::json verdicts = nlohmann::json::object();
  for (const auto& [name, n] : r.loop_verdicts) verdicts[name] = n;
  j["loops"] = {{"candidates", r.loop_candidates}, {"accepted", r.loops_accepted}, {"verdicts", verdicts}};
  auto solve = [](const global_opt::SolveStats& s) {
    return nlohmann::json{{"plane_terms", s.plane_terms}, {"pairs", s.pairs},         {"initial_cost", s.initial_cost},
                          {"final_cost", s.final_cost},   {"iterations", s.solver_iterations},
                          {"associate_s", s.associate_s}, {"solve_s", s.solve_s}};
  };
  nlohmann::json outer = nlohmann::json::array();
  for (const auto& s : r.point_to_plane) outer.push_back(solve(s));
  j["global_optimisation"] = {{"pose_graph", solve(r.pose_graph)}, {"point_to_plane", outer}};
  auto pose = [](const Pose3d& T) {
    const Eigen::Vector3d rpy = T.rpy() * (180.0 / 3.14159265358979323846);
    return nlohmann::json{{"translation_mm", {1e3 * T.translation().x(), 1e3 * T.translation().y(), 1e3 * T.translation().z()}},
                          {"rpy_deg", {rpy.x(), rpy.y(), rpy.z()}}};
  };
  nlohmann::json mount = {{"lidar", r.mount_lidar_id},
                          {"online_calibration", r.mount_calibration_online},
                          {"online_correction", pose(r.online_mount_correction)},
                          {"held_sweeps", r.held_sweeps}};
  if (r.mount) {
    mount["estimated_correction"] = pose(r.mount->correction);
    mount["T_base_lidar"] = pose(r.mount->T_base_lidar);
    mount["covariance_ok"] = r.mount->covariance_ok;
    mount["sigma_lidar_axes"] = {{"rotation_deg", {r.mount->sigma(0) * 57.29577951308232, r.mount->sigma(1) * 57.29577951308232,
                                                   r.mount->sigma(2) * 57.29577951308232}},
                                 {"translation_mm", {1e3 * r.mount->sigma(3), 1e3 * r.mount->sigma(4), 1e3 * r.mount->sigma(5)}}};
    mount["terms"] = r.mount->terms;
  }
  j["mount"] = mount;
  nlohmann::json imu = {{"applied", r.imu_mount_applied}};
  if (!r.imu_mount_why.empty()) imu["why_not"] = r.imu_mount_why;
  if (r.imu_mount) {
    const global_opt::ImuMountEstimate& e = *r.imu_mount;
    auto vec = [](const Eigen::Vector3d& v, double scale) { return nlohmann::json{scale * v.x(), scale * v.y(), scale * v.z()}; };
    imu["correction"] = pose(e.correction);
    imu["sigma_translation_mm"] = vec(e.sigma_translation_m, 1e3);
    imu["sigma_rotation_deg"] = vec(e.sigma_rotation_rad, 57.29577951308232);
    // false: the walk did not observe that axis and it stays at the rig's value
    imu["translation_observed"] = e.translation_observed;
    imu["rotation_observed"] = e.rotation_observed;
    imu["windows"] = {{"rotation", e.rotation_windows}, {"rotation_outliers", e.rotation_outliers},
                      {"translation", e.translation_windows}, {"translation_outliers", e.translation_outliers}};
    imu["residual_rms"] = {{"rotation_deg", e.rotation_rms_rad * 57.29577951308232}, {"translation_mm_s", 1e3 * e.translation_rms_m_s}};
    imu["gyro_bias_rad_s"] = vec(e.gyro_bias, 1.0);
    imu["accel_bias_start_m_s2"] = vec(e.accel_bias_start, 1.0);
    imu["accel_bias_end_m_s2"] = vec(e.accel_bias_end, 1.0);
    imu["gravity_map_m_s2"] = vec(e.gravity_map, 1.0);
  }
  j["imu_mount"] = imu;
  j["images"] = {{"captures", r.captures}, {"image_poses", r.image_poses}, {"skipped", r.captures_skipped}};
  if (!r.images_why.empty()) j["images"]["why_none"] = r.images_why;
  j["map"] = {{"points", r.map_points},
              {"without_normal", r.map_points_without_normal},
              {"by_surface_support", r.map_points_by_support},
              {"merge_and_support_s", r.support_s},
              {"surface_support",
               {{"candidates", r.support.candidates},
                {"kept", r.support.kept},
                {"kept_above_people", r.support.kept_above_people},
                {"walk_stations", r.support.walk_stations},
                {"floor_stations", r.support.floor_stations},
                {"sensor_height_above_floor_m", r.support.sensor_height_m}}},
              {"fused_points", r.fused_points},
              {"rays_cast", r.rays_cast}};
  nlohmann::json mesh = {{"written", r.mesh.has_value()}};
  if (r.mesh) {
    mesh.update({{"file", "mesh.ply"},
                 {"vertices", r.mesh_vertices},
                 {"triangles", r.mesh_triangles},
                 {"poisson_depth", r.mesh->depth},
                 {"poisson_cell_m", r.mesh->cell_m},
                 {"triangles_solved", r.mesh->triangles_solved},
                 {"triangles_dropped_low_density", r.mesh->triangles_low_density},
                 {"triangles_dropped_far_from_map", r.mesh->triangles_far},
                 {"solve_s", r.mesh->solve_s},
                 {"trim_s", r.mesh->trim_s}});
  } else {
    mesh["why"] = r.mesh_why;
  }
  j["mesh"] = mesh;
  j["depth_maps"] = {{"lens_images", r.lens_images},
                     {"written", r.depth_maps},
                     {"convention", "ray range: millimetres from the lens's projection centre along the pixel's ray, 0 = none"},
                     {"skipped", r.depth_skipped}};
  nlohmann::json stages = nlohmann::json::array();
  for (const StageTime& s : r.stages) {
    stages.push_back({{"name", s.name}, {"wall_s", s.wall_s}, {"cpu_s", s.cpu_s}, {"peak_rss_mb", s.peak_rss_mb}});
  }
  j["stages"] = stages;
  double wall = 0, cpu = 0;
  for (const StageTime& s : r.stages) wall += s.wall_s, cpu += s.cpu_s;
  j["wall_s"] = wall;
  j["cpu_s"] = cpu;
  j["peak_rss_mb"] = r.peak_rss_mb;
  j["spool_bytes"] = r.spool_bytes;
  j["outputs"] = r.outputs;
  return j;
}

void write_summary_json(const std::string& path, const MappingReport& r, bool complete, const std::string& error) {
  io::write_file_durably(path, summary_json(r, complete, error).dump(2) + "\n");
}

void print_summary_table(std::FILE* out, const MappingReport& r, const std::string& out_dir) {
  std::fprintf(out, "input       %s\n", r.input.c_str());
  for (const std::string& n : r.notices) std::fprintf(out, "warning     %s\n", n.c_str());
  std::fprintf(out, "sweeps      %llu over %.1f s, path %.1f m (tracking %llu, degraded %llu, lost %llu)\n",
               static_cast<unsigned long long>(r.sweeps), r.duration_s, r.path_m,
               static_cast<unsigned long long>(r.tracking), static_cast<unsigned long long>(r.degraded),
               static_cast<unsigned long long>(r.lost));
  std::fprintf(out, "submaps     %zu, optimisation %s\n", r.submaps, r.optimisation.c_str());
  std::string verdicts;
  for (const auto& [name, n] : r.loop_verdicts) verdicts += (verdicts.empty() ? "" : ", ") + name + " " + std::to_string(n);
  std::fprintf(out, "loops       %zu accepted of %zu candidates%s%s%s\n", r.loops_accepted, r.loop_candidates,
               verdicts.empty() ? "" : " (", verdicts.c_str(), verdicts.empty() ? "" : ")");
  if (r.mount) {
    const Eigen::Vector3d t = r.mount->correction.translation() * 1e3;
    const Eigen::Vector3d rpy = r.mount->correction.rpy() * 57.29577951308232;
    std::fprintf(out, "mount       %s corrected by %.1f %.1f %.1f mm, roll %.3f pitch %.3f yaw %.3f deg (sigma %.1f mm, %.3f deg)\n",
                 r.mount_lidar_id.c_str(), t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z(),
                 1e3 * r.mount->sigma.tail<3>().maxCoeff(), 57.29577951308232 * r.mount->sigma.head<3>().maxCoeff());
  }
  if (r.imu_mount) {
    const Eigen::Vector3d t = r.imu_mount->correction.translation() * 1e3;
    const Eigen::Vector3d rpy = r.imu_mount->correction.rpy() * 57.29577951308232;
    const Eigen::Vector3d st = r.imu_mount->sigma_translation_m * 1e3;
    std::fprintf(out, "imu mount   base %s by %.1f %.1f %.1f mm (sigma %.1f %.1f %.1f), roll %.3f pitch %.3f yaw %.3f deg%s%s\n",
                 r.imu_mount_applied ? "moved" : "not moved: estimate", t.x(), t.y(), t.z(), st.x(), st.y(), st.z(), rpy.x(),
                 rpy.y(), rpy.z(), r.imu_mount_why.empty() ? "" : ": ", r.imu_mount_why.c_str());
  } else if (!r.imu_mount_why.empty()) {
    std::fprintf(out, "imu mount   not estimated: %s\n", r.imu_mount_why.c_str());
  }
  if (r.captures > 0) {
    std::fprintf(out, "images      %zu lens poses of %zu captures%s\n", r.image_poses, r.captures,
                 r.captures_skipped.empty() ? "" : (" (" + std::to_string(r.captures_skipped.size()) + " skipped: summary.json)").c_str());
  }
  if (!r.images_why.empty()) std::fprintf(out, "images      none: %s\n", r.images_why.c_str());
  std::fprintf(out, "map         %zu points (%zu without a normal, %zu by surface support: %.1f s) from %zu fused points, %zu rays\n",
               r.map_points, r.map_points_without_normal, r.map_points_by_support, r.support_s, r.fused_points, r.rays_cast);
  if (r.mesh) {
    std::fprintf(out, "mesh        %zu triangles (Poisson depth %d, %.3f m cells; %zu dropped far from the map)\n", r.mesh_triangles,
                 r.mesh->depth, r.mesh->cell_m, r.mesh->triangles_far);
  } else if (!r.mesh_why.empty()) {
    std::fprintf(out, "mesh        none: %s\n", r.mesh_why.c_str());
  }
  if (r.lens_images > 0 || !r.depth_skipped.empty()) {
    std::fprintf(out, "depth maps  %zu of %zu lens images%s\n", r.depth_maps, r.lens_images,
                 r.depth_skipped.empty() ? "" : (" (" + std::to_string(r.depth_skipped.size()) + " skipped: summary.json)").c_str());
  }
  if (r.support.walk_stations > 0) {
    std::fprintf(out, "floor       found under %zu of %zu stations of the walk, the sensor %.2f m above it (%zu kept above people)\n",
                 r.support.floor_stations, r.support.walk_stations, r.support.sensor_height_m, r.support.kept_above_people);
  }
  std::fprintf(out, "%-11s %9s %9s %10s\n", "stage", "wall s", "cpu s", "peak MB");
  double wall = 0, cpu = 0;
  for (const StageTime& s : r.stages) {
    std::fprintf(out, "  %-9s %9.2f %9.2f %10.0f\n", s.name.c_str(), s.wall_s, s.cpu_s, s.peak_rss_mb);
    wall += s.wall_s;
    cpu += s.cpu_s;
  }
  std::fprintf(out, "  %-9s %9.2f %9.2f %10.0f\n", "total", wall, cpu, r.peak_rss_mb);
  if (!r.flags.empty()) {
    std::string f;
    for (const std::string& flag : r.flags) f += (f.empty() ? "" : ", ") + flag;
    std::fprintf(out, "flags       %s\n", f.c_str());
  }
  std::fprintf(out, "output      %s: ", out_dir.c_str());
  for (std::size_t i = 0; i < r.outputs.size(); ++i) std::fprintf(out, "%s%s", i ? ", " : "", r.outputs[i].c_str());
  std::fprintf(out, "\n");
}

}  // namespace armap::tools
