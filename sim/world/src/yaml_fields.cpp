#include "yaml_fields.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

namespace armap::sim {
namespace {

double as_number(const YamlFields& ctx, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) ctx.fail(n, key, "expected a number");
  try {
    return n.as<double>();
  } catch (const YAML::BadConversion&) {
    ctx.fail(n, key, "expected a number, got '" + n.Scalar() + "'");
  }
}

std::string join(std::initializer_list<const char*> keys) {
  std::string s;
  for (const char* k : keys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

}  // namespace

YamlFields::YamlFields(const std::string& file, const YAML::Node& node, std::string path)
    : file_(file), node_(node), path_(std::move(path)) {
  if (!node_.IsMap()) fail(node_, "", "expected a map of keys");
}

void YamlFields::fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
  std::ostringstream os;
  os << file_;
  const YAML::Mark mark = at.Mark();
  if (mark.line >= 0) os << ':' << (mark.line + 1);
  os << ": " << path_;
  if (!key.empty()) os << (path_.empty() ? "" : ".") << key;
  os << ": " << what;
  throw std::runtime_error(os.str());
}

void YamlFields::only(std::initializer_list<const char*> allowed) const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
    if (!known) fail(it->first, key, "unknown key (expected one of: " + join(allowed) + ")");
  }
}

YAML::Node YamlFields::require(const char* key) const {
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) fail(node_, key, "missing key");
  return n;
}

double YamlFields::number(const char* key) const { return as_number(*this, require(key), key); }
double YamlFields::number(const char* key, double fallback) const { return has(key) ? number(key) : fallback; }

bool YamlFields::flag(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  try {
    return n.as<bool>();
  } catch (const YAML::BadConversion&) {
    fail(n, key, "expected true or false");
  }
}

std::string YamlFields::text(const char* key) const {
  const YAML::Node n = require(key);
  if (!n.IsScalar()) fail(n, key, "expected a string");
  return n.Scalar();
}
std::string YamlFields::text(const char* key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

Eigen::Vector2d read_vec2(const YamlFields& ctx, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() != 2) ctx.fail(n, key, "expected a list of 2 numbers [x, y]");
  return {as_number(ctx, n[0], key), as_number(ctx, n[1], key)};
}

Eigen::Vector2d YamlFields::vec2(const char* key) const { return read_vec2(*this, require(key), key); }

Eigen::Vector3d YamlFields::vec3(const char* key) const {
  const YAML::Node n = require(key);
  if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected a list of 3 numbers [x, y, z]");
  return {as_number(*this, n[0], key), as_number(*this, n[1], key), as_number(*this, n[2], key)};
}

std::vector<Eigen::Vector2d> YamlFields::points2(const char* key) const {
  const YAML::Node n = sequence(key);
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 0; i < n.size(); ++i)
    pts.push_back(read_vec2(*this, n[i], std::string(key) + "[" + std::to_string(i) + "]"));
  return pts;
}

YamlFields YamlFields::map(const char* key) const {
  const YAML::Node n = require(key);
  if (!n.IsMap()) fail(n, key, "expected a map of keys");
  return YamlFields(file_, n, path_.empty() ? key : path_ + "." + key);
}

YAML::Node YamlFields::sequence(const char* key) const {
  const YAML::Node n = require(key);
  if (!n.IsSequence()) fail(n, key, "expected a list");
  return n;
}

YAML::Node load_yaml_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open the scene file");
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
}

}  // namespace armap::sim
