#include "armap/config/mounts_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "armap/config/rig_config.hpp"

namespace armap::config {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& source, const YAML::Node& node, const std::string& key,
                       const std::string& what) {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  throw RigConfigError(source + ":" + std::to_string(line) + ": " + key + ": " + what);
}

std::array<double, 3> triple(const std::string& source, const YAML::Node& parent, const std::string& name,
                             const std::string& key) {
  const YAML::Node n = parent[name];
  if (!n) fail(source, parent, key + "." + name, "missing (expected [x, y, z])");
  if (!n.IsSequence() || n.size() != 3) fail(source, n, key + "." + name, "expected a list of 3 numbers");
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(source, n[i], key + "." + name, "expected a number");
    }
    if (!std::isfinite(v[i])) fail(source, n[i], key + "." + name, "expected a finite number");
  }
  return v;
}

std::string list(const std::array<double, 3>& v) {
  std::ostringstream s;
  s.precision(9);
  s << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return s.str();
}

}  // namespace

std::string emit_mounts_yaml(const std::vector<MountEstimate>& mounts) {
  std::ostringstream out;
  out << "# Lidar mounts estimated by the offline mapping: T_base_lidar (lidar frame -> base), metres and\n"
         "# degrees, R = Rz(yaw) Ry(pitch) Rx(roll) as in rig.yaml (docs/file-formats.md \"mounts.yaml\").\n"
         "format_version: 1\nlidars:\n";
  for (const MountEstimate& m : mounts) {
    const Eigen::Vector3d t = m.T_base_lidar.translation();
    const Eigen::Vector3d rpy = m.T_base_lidar.rpy() / kDeg;
    out << "  - id: " << m.id << "\n"
        << "    translation_m: " << list({t.x(), t.y(), t.z()}) << "\n"
        << "    rpy_deg: " << list({rpy.x(), rpy.y(), rpy.z()}) << "\n";
    if (m.sigma_translation_m) out << "    sigma_translation_m: " << list(*m.sigma_translation_m) << "\n";
    if (m.sigma_rpy_deg) out << "    sigma_rpy_deg: " << list(*m.sigma_rpy_deg) << "\n";
  }
  return out.str();
}

std::vector<MountEstimate> parse_mounts(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw RigConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": not YAML: " + e.msg);
  }
  if (!root.IsMap()) throw RigConfigError(source + ":1: expected a mapping with format_version and lidars");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "format_version" && k != "lidars") fail(source, kv.first, k, "unknown key");
  }
  if (!root["format_version"]) fail(source, root, "format_version", "missing");
  int version = 0;
  try {
    version = root["format_version"].as<int>();
  } catch (const YAML::Exception&) {
    fail(source, root["format_version"], "format_version", "expected an integer");
  }
  if (version != 1) fail(source, root["format_version"], "format_version", "only version 1 is known");
  const YAML::Node lidars = root["lidars"];
  if (!lidars || !lidars.IsSequence()) fail(source, root, "lidars", "expected a list of lidars");
  std::vector<MountEstimate> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < lidars.size(); ++i) {
    const YAML::Node l = lidars[i];
    const std::string key = "lidars[" + std::to_string(i) + "]";
    if (!l.IsMap()) fail(source, l, key, "expected a mapping");
    for (const auto& kv : l) {
      const std::string k = kv.first.as<std::string>();
      if (k != "id" && k != "translation_m" && k != "rpy_deg" && k != "sigma_translation_m" && k != "sigma_rpy_deg") {
        fail(source, kv.first, key + "." + k, "unknown key");
      }
    }
    if (!l["id"] || !l["id"].IsScalar() || l["id"].as<std::string>().empty()) fail(source, l, key + ".id", "missing");
    MountEstimate m;
    m.id = l["id"].as<std::string>();
    if (!ids.insert(m.id).second) fail(source, l["id"], key + ".id", "duplicate id " + m.id);
    const std::array<double, 3> t = triple(source, l, "translation_m", key);
    const std::array<double, 3> rpy = triple(source, l, "rpy_deg", key);
    m.T_base_lidar = Pose3d::from_xyz_rpy({t[0], t[1], t[2]}, rpy[0] * kDeg, rpy[1] * kDeg, rpy[2] * kDeg);
    if (l["sigma_translation_m"]) m.sigma_translation_m = triple(source, l, "sigma_translation_m", key);
    if (l["sigma_rpy_deg"]) m.sigma_rpy_deg = triple(source, l, "sigma_rpy_deg", key);
    out.push_back(m);
  }
  return out;
}

std::vector<MountEstimate> load_mounts(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw RigConfigError(path + ": cannot open");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_mounts(text.str(), path);
}

}  // namespace armap::config
