// armap-eval map and armap-eval BUNDLE DIR run as a user runs them, on a synthetic room corner
// whose every figure is known: the JSON, the table, the PNGs, the skipped pieces, mounts and loops
// against the truth, and exit 1 with a message naming the file for bad input.
#include <png.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/config/mounts_file.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/eval/map_accuracy.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"
#include "armap/mapping/image_poses_file.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"
#include "trajectory_fixtures.hpp"

namespace armap::eval {
namespace {

namespace fs = std::filesystem;
using V = Eigen::Vector3f;

armap::test::CommandResult run_eval(const std::string& args) {
  return armap::test::run_command(std::string(ARMAP_EVAL_EXE) + " " + args + " --quiet");
}

constexpr double kT0 = 1778578203.970122814;

// A floor and two walls, 4 x 4 m each, on a 2 cm grid, with normals.
io::PointCloud corner() {
  io::PointCloud c;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) {
      const float a = (i + 0.5f) * 0.02f, b = (j + 0.5f) * 0.02f;
      c.points.insert(c.points.end(), {V(a, b, 0), V(0, a, b), V(a, 0, b)});
      c.normals.insert(c.normals.end(), {V(0, 0, 1), V(1, 0, 0), V(0, 1, 0)});
    }
  }
  return c;
}

// 9000 points on the corner away from its edges, moved along the normal: every tenth 60 cm
// (ignored, and beyond the ICP's reach), the others 1 or 3 cm to either side, so the truth is
// where the ICP's optimum lies.
float offset_of(int k) {
  if (k % 10 == 0) return 0.6f;
  const float sign = (k / 6) % 2 ? 1.0f : -1.0f;
  return sign * ((k / 3) % 2 ? 0.01f : 0.03f);
}

io::PointCloud estimate() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.8f, 3.5f);
  io::PointCloud c;
  for (int k = 0; k < 9000; ++k) {
    const float d = offset_of(k);
    const float a = u(rng), b = u(rng);
    c.points.push_back(k % 3 == 0 ? V(a, b, d) : k % 3 == 1 ? V(d, a, b) : V(a, d, b));
  }
  return c;
}

// The mean and RMS of the kept offsets, as the metric must find them.
void expected_stats(double& mean, double& rms) {
  double sum = 0, sum_sq = 0;
  int n = 0;
  for (int k = 0; k < 9000; ++k) {
    const double d = std::abs(offset_of(k));
    if (d > 0.2) continue;
    sum += d;
    sum_sq += d * d;
    ++n;
  }
  mean = sum / n;
  rms = std::sqrt(sum_sq / n);
}

bool png_decodes(const std::string& path, int& w, int& h) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) return false;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(image));
  const bool ok = png_image_finish_read(&image, nullptr, px.data(), 0, nullptr) != 0;
  w = static_cast<int>(image.width);
  h = static_cast<int>(image.height);
  return ok;
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(armap::test::read_text(path)); }

struct MapFixture {
  armap::test::ScratchDir dir{"eval_map_tool"};
  std::string gt = dir.path("gt/map.ply"), est = dir.path("est/map.ply"), out = dir.path("out");
  MapFixture() {
    fs::create_directories(dir.path("gt"));
    fs::create_directories(dir.path("est"));
    io::write_ply(gt, corner());
    io::write_ply(est, estimate());
  }
};

TEST(EvalMapTool, KnownOffsetsGiveKnownFiguresAndTwoPictures) {
  MapFixture f;
  // The visible surface: the floor only; the estimate covers some of it.
  io::PointCloud floor;
  const io::PointCloud all = corner();
  for (std::size_t i = 0; i < all.size(); i += 3) floor.points.push_back(all.points[i]);
  io::write_ply(f.dir.path("gt/visible_map.ply"), floor);
  const auto r = run_eval("map --gt " + f.gt + " --est " + f.est + " --out " + f.out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("map error"), std::string::npos) << r.output;
  const nlohmann::json j = read_json(f.out + "/eval_map.json");
  EXPECT_EQ(j["tool"], "armap-eval");
  EXPECT_EQ(j["distance"], "point_to_plane");
  double mean = 0, rms = 0;
  expected_stats(mean, rms);
  EXPECT_NEAR(j["error"]["mean_m"].get<double>(), mean, 1e-6);
  EXPECT_NEAR(j["error"]["rms_m"].get<double>(), rms, 1e-6);
  EXPECT_NEAR(j["error"]["ignored_fraction"].get<double>(), 0.1, 1e-9);
  EXPECT_EQ(j["completeness"]["source"], f.dir.path("gt/visible_map.ply"));  // found beside --gt
  EXPECT_EQ(j["completeness"]["visible_samples"].get<int>(), 40000);
  // 3000 random floor points 1-3 cm off it over [0.8, 3.5]^2: some coverage, far from all of it.
  const double c = j["completeness"]["completeness"].get<double>();
  EXPECT_GT(c, 0.2);
  EXPECT_LT(c, 0.46);
  int w = 0, h = 0;
  EXPECT_TRUE(png_decodes(f.out + "/error_topview.png", w, h));
  EXPECT_GT(w, 1000);
  EXPECT_TRUE(png_decodes(f.out + "/error_histogram.png", w, h));
  EXPECT_EQ(w, 800);
}

TEST(EvalMapTool, AlignRemovesAKnownSmallMisalignment) {
  MapFixture f;
  io::PointCloud moved = estimate();
  const Pose3d error = Pose3d::from_xyz_rpy({0.03, -0.02, 0.02}, 0.008, -0.01, 0.012);
  moved.points = transform_points(moved.points, error);
  io::write_ply(f.est, moved);
  auto r = run_eval("map --gt " + f.gt + " --est " + f.est + " --out " + f.out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(read_json(f.out + "/eval_map.json")["error"]["mean_m"].get<double>(), 0.03);
  r = run_eval("map --gt " + f.gt + " --est " + f.est + " --out " + f.out + " --align");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_json(f.out + "/eval_map.json");
  EXPECT_TRUE(j["alignment"]["converged"].get<bool>());
  double mean = 0, rms = 0;
  expected_stats(mean, rms);
  EXPECT_NEAR(j["error"]["mean_m"].get<double>(), mean, 5e-4);
  EXPECT_NEAR(j["alignment"]["translation_m"].get<double>(), (error.inverse().translation()).norm(), 1e-3);
  // No visible surface, no trajectory to cast it from: completeness skipped, and said why.
  EXPECT_EQ(j["completeness"]["source"], "skipped");
  EXPECT_NE(r.output.find("map completeness       skipped"), std::string::npos) << r.output;
}

TEST(EvalMapTool, BadInputsAreClearErrors) {
  MapFixture f;
  auto r = run_eval("map --gt " + f.dir.path("nope.ply") + " --est " + f.est);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("ground-truth map " + f.dir.path("nope.ply") + ": no such file"), std::string::npos)
      << r.output;
  // A PLY cut short: the reader's message, naming the file.
  const std::vector<std::uint8_t> bytes = armap::test::read_file(f.est);
  armap::test::write_file(f.est, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + bytes.size() / 2));
  r = run_eval("map --gt " + f.gt + " --est " + f.est);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(f.est), std::string::npos) << r.output;
  // An estimate far from the truth cannot be aligned: said so, not a silent garbage figure.
  io::PointCloud far = estimate();
  far.points = transform_points(far.points, Pose3d::from_xyz_rpy({30, 0, 0}, 0, 0, 0));
  io::write_ply(f.est, far);
  r = run_eval("map --gt " + f.gt + " --est " + f.est + " --align");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("is the map in the ground truth's frame?"), std::string::npos) << r.output;
  // The estimate without a point.
  io::write_ply(f.est, io::PointCloud{});
  r = run_eval("map --gt " + f.gt + " --est " + f.est);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no points"), std::string::npos) << r.output;
  r = run_eval("map --gt " + f.gt + " --est " + f.est + " --ignore-above 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// A whole run: the walk of the trajectory fixtures in its own map frame, the corner map in that
// frame, mounts 3 mm / 0.1 deg off for the tilted lidar, and three loop candidates.
struct RunFixture {
  armap::test::ScratchDir dir{"eval_run_tool"};
  std::string bundle = dir.path("bundle"), run = dir.path("run");
  Pose3d T_est_gt;
  std::vector<StampedPose> truth;
  RunFixture() {
    fs::create_directories(bundle + "/ground_truth");
    fs::create_directories(run);
    truth = test::sample(kT0, 60.0, 200.0, test::wobbly_walk);
    std::mt19937 rng(3);
    T_est_gt = test::random_pose(rng, 20.0);
    std::vector<io::TumPose> gt_tum, est_tum;
    for (const StampedPose& p : truth) gt_tum.push_back({p.t_s, p.pose});
    for (std::size_t i = 0; i < truth.size(); i += 20) est_tum.push_back({truth[i].t_s, T_est_gt * truth[i].pose});
    io::write_tum(bundle + "/ground_truth/trajectory.tum", gt_tum);
    io::write_tum(run + "/trajectory.tum", est_tum);
  }
  void write_maps() {
    io::write_ply(bundle + "/ground_truth/map.ply", corner());
    io::PointCloud est = estimate();
    est.points = transform_points(est.points, T_est_gt);
    io::write_ply(run + "/map.ply", est);
  }
  Pose3d truth_at(std::size_t i) const { return truth[i].pose; }
};

TEST(EvalRunTool, MissingPiecesAreSkippedNotErrors) {
  RunFixture f;
  const auto r = run_eval(f.bundle + " " + f.run);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_json(f.run + "/eval.json");
  EXPECT_LT(j["ate"]["translation_m"]["max"].get<double>(), 1e-5);
  for (const char* piece : {"map", "ghosts", "mounts", "loops"}) EXPECT_TRUE(j["skipped"].contains(piece)) << piece;
  EXPECT_NE(r.output.find("mounts                 skipped (no " + f.run + "/mounts.yaml)"), std::string::npos)
      << r.output;
}

TEST(EvalRunTool, MapMountsAndLoopsAgainstTheTruth) {
  RunFixture f;
  f.write_maps();
  const std::string source = std::getenv("ARMAP_SOURCE_DIR");
  const config::RigConfig rig = config::load_rig_config(source + "/firmware_config/rig.yaml");
  fs::copy_file(source + "/firmware_config/rig.yaml", f.bundle + "/ground_truth/extrinsics.yaml");
  std::vector<config::MountEstimate> mounts = {{rig.lidars[0].id, rig.lidars[0].T_base_lidar, {}, {}},
                                               {rig.lidars[1].id, rig.lidars[1].T_base_lidar, {}, {}}};
  mounts[1].T_base_lidar = Pose3d::from_xyz_rpy({0.003, 0, 0}, 0, 0.1 * std::numbers::pi / 180, 0) *
                           mounts[1].T_base_lidar;
  std::ofstream(f.run + "/mounts.yaml") << config::emit_mounts_yaml(mounts);
  // Loops: right and accepted, 0.2 m off and accepted (wrong), right and rejected.
  const auto loop = [&](std::size_t a, std::size_t b, bool accepted, const Eigen::Vector3d& off) {
    const Pose3d T = f.truth_at(a).inverse() * f.truth_at(b);
    const Eigen::Vector3d t = T.translation() + off;
    const Eigen::Quaterniond& q = T.rotation();
    return nlohmann::json{{"older", a},       {"newer", b}, {"accepted", accepted},
                          {"T_older_newer", {{"t", {t.x(), t.y(), t.z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}}},
                          {"older_stamp_s", f.truth[a].t_s}, {"newer_stamp_s", f.truth[b].t_s}};
  };
  const nlohmann::json loops = {loop(100, 9000, true, {0, 0, 0}), loop(200, 9500, true, {0.2, 0, 0}),
                                loop(300, 10000, false, {0.01, 0, 0})};
  std::ofstream(f.run + "/loops.json") << loops.dump();

  const auto r = run_eval(f.bundle + " " + f.run);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_json(f.run + "/eval.json");
  // The map came back through the trajectory's alignment: the known figures again.
  double mean = 0, rms = 0;
  expected_stats(mean, rms);
  EXPECT_NEAR(j["map"]["error"]["mean_m"].get<double>(), mean, 1e-5);
  EXPECT_NEAR(j["map"]["error"]["ignored_fraction"].get<double>(), 0.1, 1e-9);
  EXPECT_TRUE(fs::exists(f.run + "/error_topview.png"));
  EXPECT_EQ(j["skipped"]["ghosts"], "no " + f.bundle + "/ground_truth/dynamic.jsonl");
  const nlohmann::json& tilted = j["mounts"]["lidars"][1];
  EXPECT_NEAR(tilted["relative"]["rotation_deg"].get<double>(), 0.1, 1e-6);
  EXPECT_NEAR(j["mounts"]["lidars"][0]["absolute"]["translation_m"].get<double>(), 0.0, 1e-9);
  EXPECT_GT(tilted["absolute"]["translation_m"].get<double>(), 0.0025);
  EXPECT_EQ(j["loops"]["candidates"].get<int>(), 3);
  EXPECT_EQ(j["loops"]["accepted_wrong"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["loops"]["precision"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["loops"]["recall"].get<double>(), 0.5);
  EXPECT_EQ(j["loops"]["wrong_accepted"][0]["index"].get<int>(), 1);
  EXPECT_NE(r.output.find("precision 0.500"), std::string::npos) << r.output;
}

// The lens poses: image_poses.json in the estimate's map frame, one lens 1 cm off its true pose
// and one rotated 0.2 deg: the alignment brings the rest onto the truth exactly.
TEST(EvalRunTool, LensPosesAgainstTheTruth) {
  RunFixture f;
  const std::string source = std::getenv("ARMAP_SOURCE_DIR");
  const config::RigConfig rig = config::load_rig_config(source + "/firmware_config/rig.yaml");
  fs::copy_file(source + "/firmware_config/rig.yaml", f.bundle + "/ground_truth/extrinsics.yaml");
  mapping::LensPoses poses;
  for (std::size_t i : {1000u, 3000u, 5000u}) {
    for (int k = 0; k < 4; ++k) {
      Pose3d T = f.T_est_gt * f.truth_at(i) * rig.camera.lenses[static_cast<std::size_t>(k)].T_base_cam;
      if (i == 3000 && k == 1) T = Pose3d(T.rotation(), T.translation() + Eigen::Vector3d(0.01, 0, 0));
      if (i == 5000 && k == 2) T = T * Pose3d(so3_exp(Eigen::Vector3d(0, 0, 0.2 * std::numbers::pi / 180)), Eigen::Vector3d::Zero());
      poses.poses.push_back({static_cast<std::uint32_t>(i), k, rig.camera.lenses[static_cast<std::size_t>(k)].id,
                             seconds_to_tst(f.truth[i].t_s), "", T});
    }
  }
  std::ofstream(f.run + "/image_poses.json") << mapping::image_poses_document(poses).dump();
  auto r = run_eval(f.bundle + " " + f.run + " --no-map");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_json(f.run + "/eval.json");
  EXPECT_EQ(j["images"]["lens_poses"].get<int>(), 12);
  EXPECT_NEAR(j["images"]["translation_m"]["max"].get<double>(), 0.01, 1e-5);
  EXPECT_NEAR(j["images"]["rotation_deg"]["max"].get<double>(), 0.2, 1e-4);
  EXPECT_LT(j["images"]["translation_m"]["median"].get<double>(), 1e-5);
  // A lens the true rig does not have is an error naming the entry.
  poses.poses[0].lens = 7;
  std::ofstream(f.run + "/image_poses.json") << mapping::image_poses_document(poses).dump();
  r = run_eval(f.bundle + " " + f.run + " --no-map");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("images[0]: lens 7 is not in"), std::string::npos) << r.output;
}

// A bundle simulated with --no-map: the trajectory is measured, the map said to be unmeasured
// (in the table and as "skipped" in the JSON), never an exit 0 that looks like a measured map.
TEST(EvalRunTool, AnEstimateWithoutItsTruthIsSkippedAndMalformedPiecesAreErrors) {
  RunFixture f;
  f.write_maps();
  fs::remove(f.bundle + "/ground_truth/map.ply");
  auto r = run_eval(f.bundle + " " + f.run);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("map                    skipped (no ground truth " + f.bundle + "/ground_truth/map.ply"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("map error"), std::string::npos) << r.output;
  EXPECT_EQ(run_eval(f.bundle + " " + f.run + " --no-map").exit_code, 0);
  std::ofstream(f.run + "/loops.json") << R"([{"older": 1, "newer": 2, "accepted": true}])";
  r = run_eval(f.bundle + " " + f.run + " --no-map");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("loops.json: candidate 0: no \"T_older_newer\""), std::string::npos) << r.output;
  fs::remove(f.run + "/loops.json");
  fs::copy_file(std::string(std::getenv("ARMAP_SOURCE_DIR")) + "/firmware_config/rig.yaml",
                f.bundle + "/ground_truth/extrinsics.yaml");
  std::ofstream(f.run + "/mounts.yaml") << "format_version: 1\nlidars:\n  - id: lidar_t\n    translation_m: [1, 2]\n";
  r = run_eval(f.bundle + " " + f.run + " --no-map");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("mounts.yaml:4: lidars[0].translation_m: expected a list of 3 numbers"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace armap::eval
