#include "capture_camera.hpp"

#include <bit>
#include <filesystem>
#include <utility>

#include <nlohmann/json.hpp>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/io/jpeg.hpp"
#include "armap/io/png.hpp"
#include "armap/sim/camera/lens_renderer.hpp"

namespace armap::sim {
namespace {

namespace fs = std::filesystem;

bool same_model(const config::LensConfig& a, const config::LensConfig& b) {
  const KannalaBrandt &p = a.intrinsics, &q = b.intrinsics;
  return a.width == b.width && a.height == b.height && p.fx == q.fx && p.fy == q.fy && p.cx == q.cx && p.cy == q.cy &&
         p.k1 == q.k1 && p.k2 == q.k2 && p.k3 == q.k3 && p.k4 == q.k4;
}

std::string lens_file(const char* folder, std::uint32_t capture_id, int lens, const char* extension) {
  return std::string(folder) + "/" + std::to_string(capture_id) + "/lens" + std::to_string(lens) + "." + extension;
}

}  // namespace

CaptureCamera::CaptureCamera(const RayCaster& caster, const SceneShader& shader, const config::CameraConfig& true_camera,
                             double image_scale, std::string bundle_dir, RangeRunner runner)
    : caster_(caster), shader_(shader), dir_(std::move(bundle_dir)), runner_(std::move(runner)) {
  for (const config::LensConfig& lens : true_camera.lenses) lenses_.push_back(scaled_lens(lens, image_scale));
}

const LensRays& CaptureCamera::rays_for(const config::LensConfig& lens) {
  for (const auto& [model, rays] : tables_) {
    if (same_model(model, lens)) return *rays;
  }
  tables_.emplace_back(lens, std::make_unique<LensRays>(lens.intrinsics, lens.width, lens.height, runner_));
  return *tables_.back().second;
}

void CaptureCamera::shoot(CaptureEvent& capture, const Pose3d& T_world_base, double t_s, double exposure,
                          const Pose3d& T_map_world) {
  capture.files.clear();
  for (std::size_t k = 0; k < lenses_.size() && k < 8; ++k) {
    if ((capture.lens_mask & (1u << k)) == 0) continue;
    const config::LensConfig& lens = lenses_[k];
    const Pose3d T_world_lens = T_world_base * lens.T_base_cam;
    render_lens_into(caster_, rays_for(lens), shader_, {T_world_lens, t_s, exposure}, image_, runner_);
    const LensImage& img = image_;
    LensShotRecord rec;
    rec.capture_id = capture.capture_id;
    rec.tst_us = capture.tst_us;
    rec.lens = static_cast<int>(k);
    rec.model = lens;
    rec.T_map_lens = T_map_world * T_world_lens;
    rec.image = lens_file(bundle::kCameraDir, capture.capture_id, rec.lens, "jpg");
    rec.depth = lens_file("ground_truth/depth", capture.capture_id, rec.lens, "png");
    const fs::path image = fs::path(dir_) / rec.image, depth = fs::path(dir_) / rec.depth;
    fs::create_directories(image.parent_path());
    fs::create_directories(depth.parent_path());
    io::write_jpeg(image.string(), img.width, img.height, img.rgb, kLensJpegQuality);
    io::write_png_gray16(depth.string(), img.width, img.height, img.range_mm, kDepthZlibLevel);
    jpeg_bytes_ += fs::file_size(image);
    depth_bytes_ += fs::file_size(depth);
    capture.files.push_back(rec.image);
    shots_.push_back(std::move(rec));
  }
  // Every lens that fired has its image, unless the rig lacks a lens the mask names.
  const auto fired = static_cast<std::size_t>(std::popcount(static_cast<unsigned>(capture.lens_mask)));
  capture.status = capture.files.empty()          ? CaptureStatus::kNoImages
                   : capture.files.size() < fired ? CaptureStatus::kLensFailed
                                                  : CaptureStatus::kOk;
}

std::string lens_poses_json(const std::vector<LensShotRecord>& shots, double image_scale) {
  nlohmann::json doc;
  doc["frame"] = "map: the ground-truth world of ground_truth/trajectory.tum (z up, origin and yaw at the first pose)";
  doc["convention"] = "T_world_lens, optical frame z forward x right y down";
  doc["depth"] =
      "ground_truth/depth PNGs: 16-bit gray, millimetres of RAY RANGE (the distance from the lens's projection centre "
      "to the hit along the pixel's ray, not z-depth); 0 = outside the field of view, no hit, or beyond 65.535 m";
  doc["image_scale"] = image_scale;
  nlohmann::json captures = nlohmann::json::array();
  for (std::size_t i = 0; i < shots.size();) {
    nlohmann::json c;
    c["capture_id"] = shots[i].capture_id;
    c["tst_us"] = shots[i].tst_us;
    nlohmann::json lenses = nlohmann::json::array();
    const std::uint32_t id = shots[i].capture_id;
    for (; i < shots.size() && shots[i].capture_id == id; ++i) {
      const LensShotRecord& s = shots[i];
      const Eigen::Quaterniond& q = s.T_map_lens.rotation();
      const Eigen::Vector3d& t = s.T_map_lens.translation();
      const KannalaBrandt& m = s.model.intrinsics;
      lenses.push_back({{"lens", s.lens},
                        {"id", s.model.id},
                        {"q_xyzw", {q.x(), q.y(), q.z(), q.w()}},
                        {"t", {t.x(), t.y(), t.z()}},
                        {"image", s.image},
                        {"depth", s.depth},
                        {"width", s.model.width},
                        {"height", s.model.height},
                        {"intrinsics",
                         {{"fx", m.fx}, {"fy", m.fy}, {"cx", m.cx}, {"cy", m.cy}, {"k1", m.k1}, {"k2", m.k2}, {"k3", m.k3},
                          {"k4", m.k4}}}});
    }
    c["lenses"] = lenses;
    captures.push_back(c);
  }
  doc["captures"] = captures;
  return doc.dump(1) + "\n";
}

}  // namespace armap::sim
