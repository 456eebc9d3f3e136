// armap-sim's lens images end to end, as a user runs it: every capture lists its four JPEGs, and
// ground_truth/lens_poses.json and the depth maps agree with them; the lens poses are the true base
// pose at the shutter instant times the true lens mounts (ground_truth/trajectory.tum and
// extrinsics.yaml); every depth pixel, moved out along its ray by its RAY RANGE, lands on the
// ground-truth surface (map.ply); the bundle validates; the same seed gives the same images byte
// for byte; --no-images writes none.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/bundle/captures_log.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/io/jpeg.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/png.hpp"
#include "armap/io/tum.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/types/kannala_brandt.hpp"

namespace {

namespace fs = std::filesystem;
using armap::Pose3d;

constexpr double kScale = 0.25;  // 576 x 960 lens images: the same code as full size, 16 times faster

fs::path work_dir() {
  static const armap::test::ScratchDir dir("armap_sim_images_test");
  return dir.root();
}

// Office seed 1 takes its first capture 4.4 s in: 5.5 s hold one capture of four lenses.
std::string simulate(const std::string& name, int seed, const std::string& extra) {
  const fs::path out = work_dir() / name;
  if (fs::exists(out / "manifest.json")) return out.string();
  const armap::test::CommandResult r =
      armap::test::run_command(std::string(ARMAP_SIM_EXE) + " --scene office --seed " + std::to_string(seed) +
                               " --duration 5.5 --quiet --out " + out.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out.string();
}

std::string images_bundle() {
  return simulate("images", 1, "--map-spacing 0.05 --image-scale " + std::to_string(kScale));
}

nlohmann::json lens_poses(const std::string& bundle) {
  std::ifstream in(fs::path(bundle) / "ground_truth/lens_poses.json");
  return nlohmann::json::parse(in);
}

Pose3d pose_of(const nlohmann::json& lens) {
  const auto& q = lens.at("q_xyzw");
  const auto& t = lens.at("t");
  return {Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>()),
          Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>())};
}

armap::KannalaBrandt intrinsics_of(const nlohmann::json& lens) {
  const auto& m = lens.at("intrinsics");
  return {m.at("fx").get<double>(), m.at("fy").get<double>(), m.at("cx").get<double>(), m.at("cy").get<double>(),
          m.at("k1").get<double>(), m.at("k2").get<double>(), m.at("k3").get<double>(), m.at("k4").get<double>()};
}

// T_map_base at t_s, linear in translation and slerp in rotation between the two poses around it.
Pose3d interpolate(const std::vector<armap::io::TumPose>& poses, double t_s) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t_s,
                                   [](const armap::io::TumPose& p, double t) { return p.t_s < t; });
  EXPECT_TRUE(it != poses.begin() && it != poses.end());
  const armap::io::TumPose &b = *it, &a = *(it - 1);
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  return {a.pose.rotation().slerp(f, b.pose.rotation()),
          a.pose.translation() + f * (b.pose.translation() - a.pose.translation())};
}

TEST(SimImages, EachCaptureListsItsImagesAndTheLensPosesAgreeWithThem) {
  const std::string dir = images_bundle();
  const armap::bundle::CapturesLog log = armap::bundle::read_captures_log(dir + "/camera/captures.jsonl");
  ASSERT_EQ(log.captures.size(), 1u);
  const armap::CaptureEvent& c = log.captures[0];
  EXPECT_EQ(c.status, armap::CaptureStatus::kOk);
  EXPECT_EQ(c.files, (std::vector<std::string>{"camera/1/lens0.jpg", "camera/1/lens1.jpg", "camera/1/lens2.jpg",
                                               "camera/1/lens3.jpg"}));
  const armap::config::RigConfig rig = armap::config::load_rig_config(dir + "/ground_truth/extrinsics.yaml");
  const nlohmann::json doc = lens_poses(dir);
  EXPECT_EQ(doc.at("convention"), "T_world_lens, optical frame z forward x right y down");
  EXPECT_NE(doc.at("frame").get<std::string>().find("ground_truth/trajectory.tum"), std::string::npos);
  EXPECT_DOUBLE_EQ(doc.at("image_scale").get<double>(), kScale);
  ASSERT_EQ(doc.at("captures").size(), 1u);
  const nlohmann::json& cap = doc["captures"][0];
  EXPECT_EQ(cap.at("capture_id").get<std::uint32_t>(), c.capture_id);
  EXPECT_EQ(cap.at("tst_us").get<std::int64_t>(), c.tst_us);
  ASSERT_EQ(cap.at("lenses").size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const nlohmann::json& lens = cap["lenses"][static_cast<std::size_t>(k)];
    const armap::config::LensConfig& nominal = rig.camera.lenses[static_cast<std::size_t>(k)];
    EXPECT_EQ(lens.at("lens").get<int>(), k);
    EXPECT_EQ(lens.at("id"), nominal.id);
    EXPECT_EQ(lens.at("image"), c.files[static_cast<std::size_t>(k)]);
    EXPECT_EQ(lens.at("depth"), "ground_truth/depth/1/lens" + std::to_string(k) + ".png");
    EXPECT_EQ(lens.at("width").get<int>(), 576);
    EXPECT_EQ(lens.at("height").get<int>(), 960);
    const armap::KannalaBrandt m = intrinsics_of(lens);
    EXPECT_DOUBLE_EQ(m.fx, nominal.intrinsics.fx * kScale);
    EXPECT_DOUBLE_EQ(m.cy, nominal.intrinsics.cy * kScale);
    EXPECT_DOUBLE_EQ(m.k3, nominal.intrinsics.k3);
    EXPECT_NEAR(pose_of(lens).rotation().norm(), 1.0, 1e-12);
    // The files are there at the size the document says: a JPEG and a 16-bit depth PNG.
    const armap::io::RgbImage img = armap::io::read_jpeg(dir + "/" + lens.at("image").get<std::string>());
    const armap::io::Gray16Image depth = armap::io::read_png_gray16(dir + "/" + lens.at("depth").get<std::string>());
    EXPECT_EQ(img.width, 576);
    EXPECT_EQ(img.height, 960);
    EXPECT_EQ(depth.width, 576);
    EXPECT_EQ(depth.height, 960);
    // No depth exactly outside the lens's field of view, a depth nearly everywhere inside (a
    // closed office: only windows let rays out).
    const armap::FisheyeModel model(m);
    std::size_t inside = 0, with_depth = 0;
    for (int v = 0; v < 960; ++v) {
      for (int u = 0; u < 576; ++u) {
        const std::uint16_t mm = depth.values[static_cast<std::size_t>(v) * 576 + static_cast<std::size_t>(u)];
        if (!model.unproject(Eigen::Vector2d(u, v))) {
          ASSERT_EQ(mm, 0) << "lens " << k << " pixel " << u << " " << v << " is outside the field of view";
          continue;
        }
        ++inside;
        with_depth += mm > 0 ? 1 : 0;
      }
    }
    EXPECT_GT(with_depth, inside * 9 / 10) << "lens " << k;
    EXPECT_LT(img.rgb[0] + img.rgb[1] + img.rgb[2], 30) << "the corner outside the field of view is black";
  }
  const armap::test::CommandResult check = armap::test::run_command(std::string(ARMAP_BUNDLE_EXE) + " check " + dir);
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("1 (4 images)"), std::string::npos) << check.output;
}

TEST(SimImages, TheLensPosesAreTheTrueBasePoseAtTheShutterTimesTheTrueMounts) {
  const std::string dir = images_bundle();
  const std::vector<armap::io::TumPose> truth = armap::io::read_tum(dir + "/ground_truth/trajectory.tum");
  const armap::config::RigConfig rig = armap::config::load_rig_config(dir + "/ground_truth/extrinsics.yaml");
  const armap::config::RigConfig nominal = armap::config::load_rig_config(std::string(ARMAP_SOURCE_DIR_FOR_TEST) +
                                                                          "/firmware_config/rig.yaml");
  const nlohmann::json cap = lens_poses(dir)["captures"][0];
  const Pose3d T_map_base = interpolate(truth, static_cast<double>(cap["tst_us"].get<std::int64_t>()) * 1e-6);
  for (std::size_t k = 0; k < 4; ++k) {
    const Pose3d expected = T_map_base * rig.camera.lenses[k].T_base_cam;
    const Pose3d got = pose_of(cap["lenses"][k]);
    EXPECT_LT((got.translation() - expected.translation()).norm(), 2e-4) << "lens " << k;
    EXPECT_LT(got.rotation().angularDistance(expected.rotation()), 2e-5) << "lens " << k;
    // The true mount is not the nominal one (the rig file's): the images are taken from the truth.
    const Pose3d off = nominal.camera.lenses[k].T_base_cam.inverse() * rig.camera.lenses[k].T_base_cam;
    EXPECT_GT(off.translation().norm() + off.rotation().angularDistance(Eigen::Quaterniond::Identity()), 1e-4);
  }
}

// The ground-truth map's samples bucketed on 0.1 m cells, for nearest-sample queries.
struct MapGrid {
  armap::io::PointCloud cloud;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  static std::int64_t key(std::int64_t x, std::int64_t y, std::int64_t z) { return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791); }
  static std::int64_t cell(double c) { return static_cast<std::int64_t>(std::floor(c / 0.1)); }
  explicit MapGrid(const std::string& ply) : cloud(armap::io::read_ply(ply)) {
    for (std::uint32_t i = 0; i < cloud.points.size(); ++i) {
      const Eigen::Vector3f& p = cloud.points[i];
      cells[key(cell(p.x()), cell(p.y()), cell(p.z()))].push_back(i);
    }
  }
  // Distance from p to the plane of its nearest sample (within 0.15 m), or nullopt.
  std::optional<double> plane_distance(const Eigen::Vector3d& p) const {
    double best = 0.15 * 0.15;
    std::optional<std::uint32_t> nearest;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(key(cell(p.x()) + dx, cell(p.y()) + dy, cell(p.z()) + dz));
          if (it == cells.end()) continue;
          for (std::uint32_t i : it->second) {
            const double d2 = (cloud.points[i].cast<double>() - p).squaredNorm();
            if (d2 < best) {
              best = d2;
              nearest = i;
            }
          }
        }
    if (!nearest) return std::nullopt;
    return std::abs(cloud.normals[*nearest].cast<double>().dot(p - cloud.points[*nearest].cast<double>()));
  }
};

TEST(SimImages, EveryDepthPixelAlongItsRayLandsOnTheGroundTruthSurface) {
  const std::string dir = images_bundle();
  const MapGrid map(dir + "/ground_truth/map.ply");
  ASSERT_FALSE(map.cloud.normals.empty());
  const nlohmann::json cap = lens_poses(dir)["captures"][0];
  for (std::size_t k = 0; k < 4; ++k) {
    const nlohmann::json& lens = cap["lenses"][k];
    const armap::FisheyeModel model(intrinsics_of(lens));
    const Pose3d T_map_lens = pose_of(lens);
    const armap::io::Gray16Image depth = armap::io::read_png_gray16(dir + "/" + lens["depth"].get<std::string>());
    std::vector<double> distances;
    std::size_t far_off = 0;
    for (int v = 0; v < depth.height; v += 6) {
      for (int u = 0; u < depth.width; u += 6) {
        const std::uint16_t mm = depth.values[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width) +
                                              static_cast<std::size_t>(u)];
        if (mm == 0) continue;
        const std::optional<Eigen::Vector3d> ray = model.unproject(Eigen::Vector2d(u, v));
        ASSERT_TRUE(ray);
        // Ray range: the point is mm along the unit ray from the projection centre.
        const Eigen::Vector3d p = T_map_lens * (*ray * (mm * 1e-3));
        const std::optional<double> d = map.plane_distance(p);
        if (!d || *d > 0.005) {
          ++far_off;  // a person (not in the map), or a sample across an edge
          continue;
        }
        distances.push_back(*d);
      }
    }
    ASSERT_GT(distances.size(), 8000u) << "lens " << k;
    std::nth_element(distances.begin(), distances.begin() + static_cast<long>(distances.size() / 2), distances.end());
    std::printf("lens %zu: %zu pixels on the surface, median %.3f mm off it; %zu (%.2f %%) farther than 5 mm\n", k,
                distances.size(), distances[distances.size() / 2] * 1e3, far_off,
                100.0 * static_cast<double>(far_off) / static_cast<double>(distances.size() + far_off));
    EXPECT_LT(distances[distances.size() / 2], 0.0006) << "lens " << k << ": millimetre rounding and float vertices only";
    EXPECT_LT(far_off, (distances.size() + far_off) / 50) << "lens " << k << ": more than 2 % off the surface";
  }
}

TEST(SimImages, TheSameSeedGivesTheSameImagesAndNoImagesWritesNone) {
  const std::string a = simulate("det_a", 4, "--no-map --image-scale 0.2");
  const std::string b = simulate("det_b", 4, "--no-map --image-scale 0.2 --threads 1");
  const std::string c = simulate("det_c", 5, "--no-map --image-scale 0.2");
  const auto bytes = [](const std::string& bundle, const std::string& rel) {
    return armap::test::read_file((fs::path(bundle) / rel).string());
  };
  for (int k = 0; k < 4; ++k) {
    const std::string image = "camera/1/lens" + std::to_string(k) + ".jpg";
    const std::string depth = "ground_truth/depth/1/lens" + std::to_string(k) + ".png";
    EXPECT_FALSE(bytes(a, image).empty());
    EXPECT_TRUE(bytes(a, image) == bytes(b, image)) << image << " differs between two runs of seed 4";
    EXPECT_TRUE(bytes(a, depth) == bytes(b, depth)) << depth;
    EXPECT_FALSE(bytes(a, image) == bytes(c, image)) << image << " is the same for seeds 4 and 5";
  }
  EXPECT_TRUE(bytes(a, "ground_truth/lens_poses.json") == bytes(b, "ground_truth/lens_poses.json"));

  const std::string none = simulate("none", 4, "--no-map --no-images");
  const armap::bundle::CapturesLog log = armap::bundle::read_captures_log(none + "/camera/captures.jsonl");
  ASSERT_EQ(log.captures.size(), 1u);
  EXPECT_EQ(log.captures[0].status, armap::CaptureStatus::kNoImages);
  EXPECT_TRUE(log.captures[0].files.empty());
  EXPECT_FALSE(fs::exists(fs::path(none) / "camera/1"));
  EXPECT_FALSE(fs::exists(fs::path(none) / "ground_truth/depth"));
  EXPECT_FALSE(fs::exists(fs::path(none) / "ground_truth/lens_poses.json"));
  // Rendering takes nothing from the other streams' random numbers: the lidar bytes are the same.
  EXPECT_TRUE(bytes(a, "lidar.pcap") == bytes(none, "lidar.pcap"));
  EXPECT_TRUE(bytes(a, "can.log") == bytes(none, "can.log"));
}

}  // namespace
