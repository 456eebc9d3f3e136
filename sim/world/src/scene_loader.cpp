// load_scene: the scene file (YAML) to a Scene. The file holds primitives a scene author writes
// by hand; MeshBuilder turns them into triangles.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/sim/world/scene.hpp"
#include "mesh_builder.hpp"
#include "route_spline.hpp"
#include "yaml_fields.hpp"

namespace armap::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

class SceneFileParser {
 public:
  SceneFileParser(const std::string& file, Scene& scene) : file_(file), scene_(scene), builder_(scene) {}

  void parse(const YAML::Node& root) {
    const YamlFields top(file_, root, "");
    top.only({"name", "interior", "interior_openings", "base_height_m", "materials", "geometry", "route", "people"});
    scene_.name = top.text("name", std::filesystem::path(file_).stem().string());
    scene_.base_height_m = top.number("base_height_m", 1.3);
    if (top.has("interior")) {
      const YamlFields interior = top.map("interior");
      interior.only({"min", "max"});
      scene_.interior_min = interior.vec3("min");
      scene_.interior_max = interior.vec3("max");
    } else {
      scene_.interior_min = Eigen::Vector3d::Constant(-1e9);
      scene_.interior_max = Eigen::Vector3d::Constant(1e9);
    }
    if (top.has("interior_openings")) {
      const YAML::Node openings = top.sequence("interior_openings");
      for (std::size_t i = 0; i < openings.size(); ++i) {
        const std::string where = "interior_openings[" + std::to_string(i) + "]";
        if (!openings[i].IsMap()) top.fail(openings[i], where, "expected {min: [x, y, z], max: [x, y, z]}");
        const YamlFields box(file_, openings[i], where);
        box.only({"min", "max"});
        scene_.interior_openings.push_back({box.vec3("min"), box.vec3("max")});
      }
    }
    parse_materials(top);
    const YAML::Node geometry = top.sequence("geometry");
    for (std::size_t i = 0; i < geometry.size(); ++i) parse_primitive(top, geometry[i], i);
    builder_.finish();
    parse_route(top.map("route"));
    if (top.has("people")) {
      const YAML::Node people = top.sequence("people");
      for (std::size_t i = 0; i < people.size(); ++i)
        parse_person(YamlFields(file_, people[i], "people[" + std::to_string(i) + "]"));
    }
  }

 private:
  void parse_materials(const YamlFields& top) {
    const YAML::Node list = top.sequence("materials");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YamlFields m(file_, list[i], "materials[" + std::to_string(i) + "]");
      m.only({"name", "reflectivity"});
      Material mat;
      mat.name = m.text("name");
      mat.reflectivity = m.number("reflectivity");
      if (mat.reflectivity < 0.0 || mat.reflectivity > 255.0) m.fail("reflectivity", "expected 0..255");
      scene_.materials.push_back(mat);
    }
    if (scene_.materials.empty()) top.fail("materials", "expected at least one material");
  }

  std::uint16_t material(const YamlFields& f, const char* key = "material") const {
    const std::string name = f.text(key);
    for (std::size_t i = 0; i < scene_.materials.size(); ++i)
      if (scene_.materials[i].name == name) return static_cast<std::uint16_t>(i);
    f.fail(f.node()[key], key, "unknown material '" + name + "'");
  }

  // Offsets of an optional `array: {count: [nx, ny], step_m: [dx, dy]}`.
  std::vector<Eigen::Vector2d> array_offsets(const YamlFields& f) const {
    if (!f.has("array")) return {Eigen::Vector2d::Zero()};
    const YamlFields a = f.map("array");
    a.only({"count", "step_m"});
    const Eigen::Vector2d count = a.vec2("count"), step = a.vec2("step_m");
    if (count.x() < 1 || count.y() < 1 || count.x() != std::floor(count.x()) || count.y() != std::floor(count.y()))
      a.fail("count", "expected two whole numbers >= 1");
    std::vector<Eigen::Vector2d> offsets;
    for (int j = 0; j < static_cast<int>(count.y()); ++j)
      for (int i = 0; i < static_cast<int>(count.x()); ++i) offsets.emplace_back(i * step.x(), j * step.y());
    return offsets;
  }

  static double positive(const YamlFields& f, const char* key, double fallback = -1.0) {
    const double v = fallback >= 0.0 ? f.number(key, fallback) : f.number(key);
    if (!(v > 0.0)) f.fail(key, "expected a positive number");
    return v;
  }

  void parse_primitive(const YamlFields& top, const YAML::Node& item, std::size_t index) {
    const std::string where = "geometry[" + std::to_string(index) + "]";
    if (!item.IsMap() || item.size() != 1)
      top.fail(item, where, "expected one primitive: {slab|box|wall|cylinder|ellipsoid|tree|car: {...}}");
    const std::string kind = item.begin()->first.as<std::string>();
    const YamlFields f(file_, item.begin()->second, where + "." + kind);
    try {
      if (kind == "slab") return slab(f);
      if (kind == "box") return box(f);
      if (kind == "wall") return wall(f);
      if (kind == "cylinder") return cylinder(f);
      if (kind == "ellipsoid") return ellipsoid(f);
      if (kind == "tree") return tree(f);
      if (kind == "car") return car(f);
    } catch (const std::invalid_argument& e) {
      f.fail("", e.what());
    }
    top.fail(item.begin()->first, where + "." + kind,
             "unknown primitive (expected slab, box, wall, cylinder, ellipsoid, tree or car)");
  }

  void slab(const YamlFields& f) {
    f.only({"min", "max", "z_m", "material"});
    const Eigen::Vector2d lo = f.vec2("min"), hi = f.vec2("max"), z = f.vec2("z_m");
    if (!(hi.x() > lo.x() && hi.y() > lo.y())) f.fail("max", "expected max > min in x and y");
    if (!(z.y() > z.x())) f.fail("z_m", "expected [z_bottom, z_top] with z_top > z_bottom");
    builder_.add_box(0.5 * (lo + hi), z.x(), {hi.x() - lo.x(), hi.y() - lo.y(), z.y() - z.x()}, 0.0, material(f));
  }

  void box(const YamlFields& f) {
    f.only({"centre", "size_m", "base_z_m", "yaw_deg", "material", "array"});
    const Eigen::Vector2d c = f.vec2("centre");
    const Eigen::Vector3d size = f.vec3("size_m");
    if ((size.array() <= 0.0).any()) f.fail("size_m", "expected positive sizes");
    const double z0 = f.number("base_z_m", 0.0), yaw = f.number("yaw_deg", 0.0) * kDegToRad;
    const auto mat = material(f);
    for (const auto& o : array_offsets(f)) builder_.add_box(c + o, z0, size, yaw, mat);
  }

  void wall(const YamlFields& f) {
    f.only({"points", "closed", "thickness_m", "height_m", "base_z_m", "material", "openings"});
    WallSpec w;
    w.points = f.points2("points");
    if (w.points.size() < 2) f.fail("points", "expected at least 2 points");
    w.closed = f.flag("closed", false);
    w.thickness_m = positive(f, "thickness_m");
    w.height_m = positive(f, "height_m");
    w.base_z_m = f.number("base_z_m", 0.0);
    if (f.has("openings")) {
      const YAML::Node list = f.sequence("openings");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const YamlFields o(file_, list[i], f.path() + ".openings[" + std::to_string(i) + "]");
        o.only({"segment", "at_m", "width_m", "bottom_m", "top_m"});
        WallOpening op;
        op.segment = static_cast<int>(o.number("segment"));
        const double at = o.number("at_m"), width = positive(o, "width_m");
        op.from_m = at - 0.5 * width;
        op.to_m = at + 0.5 * width;
        op.bottom_m = o.number("bottom_m", 0.0);
        op.top_m = o.number("top_m", 2.1);
        w.openings.push_back(op);
      }
    }
    builder_.add_wall(w, material(f));
  }

  void cylinder(const YamlFields& f) {
    f.only({"centre", "radius_m", "height_m", "base_z_m", "material", "array"});
    const Eigen::Vector2d c = f.vec2("centre");
    const double r = positive(f, "radius_m"), h = positive(f, "height_m"), z0 = f.number("base_z_m", 0.0);
    const auto mat = material(f);
    for (const auto& o : array_offsets(f)) builder_.add_cylinder(c + o, r, z0, z0 + h, mat);
  }

  void ellipsoid(const YamlFields& f) {
    f.only({"centre", "radii_m", "material", "array"});
    const Eigen::Vector3d c = f.vec3("centre"), r = f.vec3("radii_m");
    if ((r.array() <= 0.0).any()) f.fail("radii_m", "expected positive radii");
    const auto mat = material(f);
    for (const auto& o : array_offsets(f)) builder_.add_ellipsoid(c + Eigen::Vector3d(o.x(), o.y(), 0.0), r, mat);
  }

  // A trunk (cylinder) with a crown (ellipsoid) whose bottom overlaps the trunk's top.
  void tree(const YamlFields& f) {
    f.only(
        {"centre", "trunk_radius_m", "trunk_height_m", "crown_radii_m", "trunk_material", "crown_material", "array"});
    const Eigen::Vector2d c = f.vec2("centre");
    const double r = positive(f, "trunk_radius_m"), h = positive(f, "trunk_height_m");
    const Eigen::Vector3d crown = f.vec3("crown_radii_m");
    if ((crown.array() <= 0.0).any()) f.fail("crown_radii_m", "expected positive radii");
    const auto trunk_mat = material(f, "trunk_material"), crown_mat = material(f, "crown_material");
    for (const auto& o : array_offsets(f)) {
      builder_.add_cylinder(c + o, r, 0.0, h + 0.3 * crown.z(), trunk_mat);
      builder_.add_ellipsoid({c.x() + o.x(), c.y() + o.y(), h + crown.z()}, crown, crown_mat);
    }
  }

  // A parked car as stacked boxes: wheels, body (with ground clearance) and a shorter cabin.
  void car(const YamlFields& f) {
    f.only({"centre", "yaw_deg", "length_m", "width_m", "height_m", "material", "array"});
    const Eigen::Vector2d c = f.vec2("centre");
    const double yaw = f.number("yaw_deg", 0.0) * kDegToRad;
    const double len = positive(f, "length_m", 4.4), wid = positive(f, "width_m", 1.8);
    const double hgt = positive(f, "height_m", 1.45);
    const auto mat = material(f);
    const Eigen::Vector2d ux(std::cos(yaw), std::sin(yaw)), uy(-ux.y(), ux.x());
    for (const auto& o : array_offsets(f)) {
      const Eigen::Vector2d p = c + o;
      const double body_z0 = 0.3, body_z1 = 0.58 * hgt + 0.1;
      builder_.add_box(p, body_z0, {len, wid, body_z1 - body_z0}, yaw, mat);
      builder_.add_box(p - 0.05 * len * ux, body_z1, {0.55 * len, 0.9 * wid, hgt - body_z1}, yaw, mat);
      for (const double sx : {-0.32, 0.32})
        for (const double sy : {-0.5, 0.5})
          builder_.add_box(p + sx * len * ux + sy * (wid - 0.24) * uy, 0.0, {0.62, 0.22, 0.36}, yaw, mat);
    }
  }

  void parse_route(const YamlFields& r) {
    r.only({"cruise_speed_m_s", "loop_back_to_start", "waypoints"});
    scene_.route.cruise_speed_m_s = positive(r, "cruise_speed_m_s", 1.2);
    scene_.route.loop_back_to_start = r.flag("loop_back_to_start", true);
    const YAML::Node list = r.sequence("waypoints");
    for (std::size_t i = 0; i < list.size(); ++i) {
      RouteWaypoint w;
      const std::string key = "waypoints[" + std::to_string(i) + "]";
      if (list[i].IsSequence()) {
        w.xy = read_vec2(r, list[i], key);
      } else {
        const YamlFields wf(file_, list[i], r.path() + "." + key);
        wf.only({"xy", "stop_s"});
        w.xy = wf.vec2("xy");
        w.stop_s = wf.number("stop_s", 0.0);
        if (w.stop_s < 0.0) wf.fail("stop_s", "expected a duration >= 0");
      }
      scene_.route.waypoints.push_back(w);
    }
    if (scene_.route.waypoints.size() < 2) r.fail("waypoints", "expected at least 2 waypoints");
    std::vector<Eigen::Vector2d> polygon;
    for (const auto& w : scene_.route.waypoints) polygon.push_back(w.xy);
    try {
      RouteSpline(polygon, scene_.route.loop_back_to_start);
    } catch (const std::invalid_argument& e) {
      r.fail("waypoints", e.what());
    }
  }

  void parse_person(const YamlFields& p) {
    p.only({"id", "radius_m", "height_m", "speed_m_s", "start_delay_s", "reflectivity", "path"});
    PersonSpec s;
    s.id = p.text("id");
    s.radius_m = positive(p, "radius_m", 0.25);
    s.height_m = positive(p, "height_m", 1.75);
    s.speed_m_s = positive(p, "speed_m_s", 1.0);
    s.start_delay_s = p.number("start_delay_s", 0.0);
    s.reflectivity = p.number("reflectivity", 25.0);
    s.path = p.points2("path");
    if (s.path.size() < 2) p.fail("path", "expected at least 2 points");
    scene_.people.push_back(std::move(s));
  }

  const std::string& file_;
  Scene& scene_;
  MeshBuilder builder_;
};

}  // namespace

Scene load_scene(const std::string& path) {
  Scene scene;
  SceneFileParser parser(path, scene);
  parser.parse(load_yaml_file(path));
  return scene;
}

}  // namespace armap::sim
