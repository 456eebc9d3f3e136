// mounts.yaml: what emit_mounts_yaml writes, load_mounts reads back to the same mounts; every
// malformed file is refused with FILE:LINE: KEY.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "armap/config/mounts_file.hpp"
#include "armap/config/rig_config.hpp"

namespace armap::config {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_mounts(text, "m.yaml");
  } catch (const RigConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MountsFile, RoundTripsPosesAndSigmas) {
  const double deg = std::numbers::pi / 180;
  std::vector<MountEstimate> in = {
      {"lidar_h", Pose3d::from_xyz_rpy({0.05, 0, 0.35}, 0, 0, 0), {}, {}},
      {"lidar_t", Pose3d::from_xyz_rpy({0.1213, 0.0007, 0.2004}, 0.02 * deg, 25.11 * deg, -0.05 * deg),
       std::array<double, 3>{0.001, 0.002, 0.003}, std::array<double, 3>{0.01, 0.02, 0.03}}};
  const std::vector<MountEstimate> out = parse_mounts(emit_mounts_yaml(in), "m.yaml");
  ASSERT_EQ(out.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out[i].id, in[i].id);
    EXPECT_LT((out[i].T_base_lidar.translation() - in[i].T_base_lidar.translation()).norm(), 1e-9);
    EXPECT_LT(rotation_angle_between(out[i].T_base_lidar.rotation(), in[i].T_base_lidar.rotation()), 1e-8);
  }
  EXPECT_FALSE(out[0].sigma_translation_m.has_value());
  ASSERT_TRUE(out[1].sigma_rpy_deg.has_value());
  EXPECT_DOUBLE_EQ((*out[1].sigma_rpy_deg)[2], 0.03);
}

TEST(MountsFile, RefusesMalformedFilesWithTheLineAndKey) {
  const std::string head = "format_version: 1\nlidars:\n";
  EXPECT_EQ(error_of("format_version: 2\nlidars: []\n"), "m.yaml:1: format_version: only version 1 is known");
  EXPECT_EQ(error_of(head + "  - id: a\n    translation_m: [0, 0, 0]\n"), "m.yaml:3: lidars[0].rpy_deg: missing (expected [x, y, z])");
  EXPECT_EQ(error_of(head + "  - id: a\n    translation_m: [0, 0, .nan]\n    rpy_deg: [0, 0, 0]\n"),
            "m.yaml:4: lidars[0].translation_m: expected a finite number");
  EXPECT_EQ(error_of(head + "  - id: a\n    translation_m: [0, 0, 0]\n    rpy_deg: [0, 0, 0]\n    colour: red\n"),
            "m.yaml:6: lidars[0].colour: unknown key");
  EXPECT_EQ(error_of(head + "  - {id: a, translation_m: [0, 0, 0], rpy_deg: [0, 0, 0]}\n"
                            "  - {id: a, translation_m: [0, 0, 0], rpy_deg: [0, 0, 0]}\n"),
            "m.yaml:4: lidars[1].id: duplicate id a");
  EXPECT_EQ(error_of("- 1\n"), "m.yaml:1: expected a mapping with format_version and lidars");
  EXPECT_NE(error_of("lidars: [\n").find("m.yaml:"), std::string::npos);
  EXPECT_THROW(load_mounts("/nonexistent/mounts.yaml"), RigConfigError);
}

}  // namespace
}  // namespace armap::config
