// Scene files: the built-in scenes load, and mistakes are reported with file, line and key.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "armap/sim/world/scene.hpp"
#include "scene_test_util.hpp"

namespace armap::sim {
namespace {

std::string load_error(const std::string& path) {
  try {
    load_scene(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneLoader, BuiltInScenesLoad) {
  for (const char* name : {"office"}) {
    SCOPED_TRACE(name);
    const Scene scene = load_scene(scene_path(name));
    EXPECT_EQ(scene.name, name);
    EXPECT_GT(scene.mesh.triangles.size(), 100u);
    EXPECT_EQ(scene.mesh.triangles.size(), scene.mesh.triangle_material.size());
    EXPECT_EQ(scene.mesh.triangles.size(), scene.mesh.triangle_visible.size());
    EXPECT_GE(scene.route.waypoints.size(), 4u);
    EXPECT_GE(scene.people.size(), 3u);
  }
}

TEST(SceneLoader, UnknownKeyNamesFileLineAndKey) {
  const std::string path = test::write_temp_scene(
      "bad_key", test::minimal_scene("  - box: {centre: [0, 0], size_m: [1, 1, 1], material: m}\n"
                                     "  - box: {centre: [0, 0], sise_m: [1, 1, 1], material: m}\n"));
  const std::string err = load_error(path);
  EXPECT_NE(err.find(path + ":6:"), std::string::npos) << err;
  EXPECT_NE(err.find("geometry[1].box.sise_m"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown key"), std::string::npos) << err;
}

TEST(SceneLoader, MissingKeyNamesFileLineAndKey) {
  const std::string path = test::write_temp_scene(
      "missing_key", test::minimal_scene("  - cylinder: {centre: [0, 0], height_m: 2, material: m}\n"));
  const std::string err = load_error(path);
  EXPECT_NE(err.find(path + ":5:"), std::string::npos) << err;
  EXPECT_NE(err.find("geometry[0].cylinder.radius_m: missing key"), std::string::npos) << err;
}

TEST(SceneLoader, BadTypeNamesFileLineAndKey) {
  const std::string path = test::write_temp_scene("bad_type", test::minimal_scene("  - box:\n"
                                                                                  "      centre: [0, 0]\n"
                                                                                  "      size_m: [1, one, 1]\n"
                                                                                  "      material: m\n"));
  const std::string err = load_error(path);
  EXPECT_NE(err.find(path + ":7:"), std::string::npos) << err;
  EXPECT_NE(err.find("geometry[0].box.size_m: expected a number"), std::string::npos) << err;
}

TEST(SceneLoader, UnknownMaterialAndPrimitive) {
  EXPECT_NE(
      load_error(test::write_temp_scene(
                     "bad_mat", test::minimal_scene("  - box: {centre: [0, 0], size_m: [1, 1, 1], material: gold}\n")))
          .find("unknown material 'gold'"),
      std::string::npos);
  EXPECT_NE(
      load_error(test::write_temp_scene("bad_prim", test::minimal_scene("  - cone: {}\n"))).find("unknown primitive"),
      std::string::npos);
}

TEST(SceneLoader, OpeningOutsideItsSegmentIsRejected) {
  const std::string err = load_error(test::write_temp_scene(
      "bad_door", test::minimal_scene("  - wall:\n"
                                      "      points: [[0, 0], [3, 0]]\n"
                                      "      thickness_m: 0.2\n"
                                      "      height_m: 3\n"
                                      "      material: m\n"
                                      "      openings: [{segment: 0, at_m: 2.8, width_m: 1.0}]\n")));
  EXPECT_NE(err.find(":6: geometry[0].wall: opening"), std::string::npos) << err;
}

TEST(SceneLoader, YamlSyntaxErrorNamesLine) {
  const std::string path = test::write_temp_scene("syntax", "name: x\nmaterials: [\n  {name: m\n");
  const std::string err = load_error(path);
  EXPECT_NE(err.find(path + ":"), std::string::npos) << err;
  EXPECT_NE(err.find("YAML syntax"), std::string::npos) << err;
}

}  // namespace
}  // namespace armap::sim
