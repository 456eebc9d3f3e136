#include "armap/mapping/image_poses_file.hpp"

#include <cmath>
#include <stdexcept>

namespace armap::mapping {
namespace {

constexpr const char* kFormat = "armap-image-poses";
constexpr int kVersion = 1;

double number(const nlohmann::json& j, const std::string& what) {
  if (!j.is_number()) throw std::runtime_error(what + ": expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw std::runtime_error(what + ": not finite");
  return v;
}

const nlohmann::json& member(const nlohmann::json& j, const char* key, const std::string& what) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(what + ": no \"" + key + "\"");
  return j[key];
}

}  // namespace

nlohmann::json image_poses_document(const LensPoses& poses) {
  nlohmann::json images = nlohmann::json::array();
  for (const LensPose& p : poses.poses) {
    const Eigen::Vector3d& t = p.T_map_cam.translation();
    const Eigen::Quaterniond& q = p.T_map_cam.rotation();
    images.push_back({{"capture_id", p.capture_id},
                      {"lens", p.lens},
                      {"lens_id", p.lens_id},
                      {"stamp_s", tst_to_seconds(p.tst_us)},
                      {"file", p.file},
                      {"T_map_cam", {{"t", {t.x(), t.y(), t.z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}}}});
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"frame", "T_map_cam: the lens's optical frame (z forward, x right, y down) into the map frame, metres"},
          {"images", images},
          {"skipped", poses.skipped}};
}

std::vector<LensPose> parse_image_poses(const nlohmann::json& document, const std::string& source) {
  if (!document.is_object() || document.value("format", std::string{}) != kFormat) {
    throw std::runtime_error(source + ": not an armap-image-poses document");
  }
  if (document.value("version", 0) != kVersion) {
    throw std::runtime_error(source + ": version " + document.value("version", nlohmann::json()).dump() +
                             " (this reader knows " + std::to_string(kVersion) + ")");
  }
  const nlohmann::json& images = member(document, "images", source);
  if (!images.is_array()) throw std::runtime_error(source + ": images: expected an array");
  std::vector<LensPose> out;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string what = source + ": images[" + std::to_string(i) + "]";
    const nlohmann::json& im = images[i];
    LensPose p;
    const nlohmann::json& id = member(im, "capture_id", what);
    const nlohmann::json& lens = member(im, "lens", what);
    if (!id.is_number_unsigned() || !lens.is_number_integer()) {
      throw std::runtime_error(what + ": capture_id and lens must be integers");
    }
    p.capture_id = id.get<std::uint32_t>();
    p.lens = lens.get<int>();
    p.lens_id = member(im, "lens_id", what).is_string() ? im["lens_id"].get<std::string>() : "";
    p.tst_us = seconds_to_tst(number(member(im, "stamp_s", what), what + ": stamp_s"));
    if (im.contains("file") && im["file"].is_string()) p.file = im["file"].get<std::string>();
    const nlohmann::json& T = member(im, "T_map_cam", what);
    const nlohmann::json& t = member(T, "t", what + ": T_map_cam");
    const nlohmann::json& q = member(T, "q", what + ": T_map_cam");
    if (!t.is_array() || t.size() != 3 || !q.is_array() || q.size() != 4) {
      throw std::runtime_error(what + ": T_map_cam: expected t of 3 and q of 4 numbers");
    }
    const Eigen::Quaterniond rot(number(q[3], what + ": q"), number(q[0], what + ": q"), number(q[1], what + ": q"),
                                 number(q[2], what + ": q"));
    if (std::abs(rot.norm() - 1.0) > 1e-6) throw std::runtime_error(what + ": T_map_cam.q is not a unit quaternion");
    p.T_map_cam = Pose3d(rot, Eigen::Vector3d(number(t[0], what + ": t"), number(t[1], what + ": t"),
                                              number(t[2], what + ": t")));
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace armap::mapping
