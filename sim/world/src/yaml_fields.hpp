// Reading scene-file fields with errors that say where: "file:line: path.key: what was expected".
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

namespace armap::sim {

class YamlFields {
 public:
  // `node` is a map found at `path` (e.g. "geometry[3].box") in `file`.
  YamlFields(const std::string& file, const YAML::Node& node, std::string path);

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  bool has(const char* key) const { return node_[key].IsDefined(); }
  // Every key of the map must be one of `allowed`.
  void only(std::initializer_list<const char*> allowed) const;

  double number(const char* key) const;
  double number(const char* key, double fallback) const;
  bool flag(const char* key, bool fallback) const;
  std::string text(const char* key) const;
  std::string text(const char* key, const std::string& fallback) const;
  Eigen::Vector2d vec2(const char* key) const;
  Eigen::Vector3d vec3(const char* key) const;
  std::vector<Eigen::Vector2d> points2(const char* key) const;  // [[x, y], ...]
  // A sub-map (for nested objects).
  YamlFields map(const char* key) const;
  // A sequence; error if absent (or not a sequence).
  YAML::Node sequence(const char* key) const;

  // The error for `key` (or the map itself when key is empty) at the node's line.
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const { fail(node_, key, what); }

  const std::string& file() const { return file_; }

 private:
  YAML::Node require(const char* key) const;
  std::string file_;
  YAML::Node node_;
  std::string path_;
};

// yaml-cpp's own parse errors, rethrown as "file:line: ..." runtime_errors.
YAML::Node load_yaml_file(const std::string& file);
Eigen::Vector2d read_vec2(const YamlFields& ctx, const YAML::Node& n, const std::string& key);

}  // namespace armap::sim
