// armap-map as a user runs it, on simulated bundles: what a clean run writes, and what each bad
// input of issue 10 gives: a clear message, a result where one is possible, flagged in
// summary.json, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/eval/association.hpp"
#include "armap/eval/ate.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/io/colmap_text.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using armap::test::CommandResult;
using armap::test::run_command;

fs::path work_dir() {
  static const armap::test::ScratchDir dir("armap_map_e2e");
  return dir.root();
}

fs::path office() {
  const fs::path out = work_dir() / "office";
  if (fs::exists(out / "manifest.json")) return out;
  const CommandResult r = run_command(std::string(ARMAP_SIM_EXE) +
                                      " --scene office --seed 5 --duration 25 --quiet --no-map --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

fs::path copy_of_office(const std::string& name) {
  const fs::path to = work_dir() / name;
  fs::remove_all(to);
  fs::copy(office(), to, fs::copy_options::recursive);
  return to;
}

struct MapRun {
  CommandResult command;
  fs::path out;
  nlohmann::json summary;
};

// The mesh (Poisson: tens of seconds on these walks) only where a test asks for it.
MapRun map(const fs::path& bundle, const std::string& name, const std::string& options = "--no-mesh") {
  MapRun r;
  r.out = work_dir() / ("map_" + name);
  r.command = run_command(std::string(ARMAP_MAP_EXE) + " " + bundle.string() + " -o " + r.out.string() + " " + options +
                          " --quiet 2>&1");
  if (fs::exists(r.out / "summary.json")) {
    r.summary = nlohmann::json::parse(armap::test::read_text((r.out / "summary.json").string()));
  }
  return r;
}

bool has_flag(const MapRun& r, const std::string& flag) {
  for (const auto& f : r.summary["flags"]) {
    if (f == flag) return true;
  }
  return false;
}

double ate_rmse(const fs::path& bundle, const MapRun& r) {
  const auto est = armap::eval::load_tum_trajectory((r.out / "trajectory.tum").string());
  const auto ref = armap::eval::load_tum_trajectory((bundle / "ground_truth/trajectory.tum").string());
  return armap::eval::compute_ate(armap::eval::associate(est, ref), armap::eval::AlignMode::kSE3).translation_m.rmse;
}

// 25 s of the office close no loop (its first revisit is at ~55 s): the walk without a loop is
// mapped all the same, flagged no_loop, with the mount estimated from consecutive submaps.
TEST(MapE2e, CleanWalkWithoutALoopWritesEveryProduct) {
  const MapRun r = map(office(), "clean", "");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_TRUE(r.summary["complete"].get<bool>());
  EXPECT_EQ(r.summary["tool"], "armap-map");
  EXPECT_EQ(r.summary["flags"], nlohmann::json::array({"no_loop"})) << r.summary["flags"];
  EXPECT_EQ(r.summary["loops"]["accepted"].get<int>(), 0);
  const nlohmann::json loops = nlohmann::json::parse(armap::test::read_text((r.out / "loops.json").string()));
  EXPECT_EQ(loops["format"], "armap-loops");
  EXPECT_TRUE(fs::exists(r.out / "mounts.yaml"));
  EXPECT_TRUE(fs::exists(r.out / "mount_rig_fragment.yaml"));
  const std::string png = armap::test::read_text((r.out / "topview.png").string());
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::uint64_t sweeps = r.summary["sweeps"]["count"];
  EXPECT_GT(sweeps, 240U);
  EXPECT_EQ(armap::io::read_tum((r.out / "trajectory.tum").string()).size(), sweeps);  // every scan's pose
  EXPECT_LT(ate_rmse(office(), r), 0.03);

  const armap::io::PointCloud ply = armap::io::read_ply((r.out / "map.ply").string());
  EXPECT_GT(ply.size(), 50'000U);
  ASSERT_EQ(ply.normals.size(), ply.size());
  ASSERT_EQ(ply.observations.size(), ply.size());
  EXPECT_EQ(ply.size(), r.summary["map"]["points"].get<std::size_t>());
  std::size_t unit = 0;
  for (std::size_t i = 0; i < ply.size(); ++i) unit += std::abs(ply.normals[i].norm() - 1.0f) < 1e-3f;
  EXPECT_GT(unit, ply.size() * 95 / 100);  // a few isolated voxels have no plane
  const std::string header = armap::test::read_text((r.out / "map.pcd").string()).substr(0, 400);
  EXPECT_NE(header.find("DATA binary_compressed"), std::string::npos) << header;
  const armap::io::PointCloud pcd = armap::io::read_pcd((r.out / "map.pcd").string());
  EXPECT_EQ(pcd.size(), ply.size());
  // The mesh: written, its vertices on the map's surface (within the trim's reach of a map point).
  ASSERT_TRUE(r.summary["mesh"]["written"].get<bool>()) << r.summary["mesh"];
  const armap::io::PointCloud mesh = armap::io::read_ply((r.out / "mesh.ply").string());
  EXPECT_EQ(mesh.size(), r.summary["mesh"]["vertices"].get<std::size_t>());
  EXPECT_GT(r.summary["mesh"]["triangles"].get<std::size_t>(), mesh.size());
  EXPECT_NE(armap::test::read_text((r.out / "mesh.ply").string()).substr(0, 400).find("element face"), std::string::npos);
  // The AR Map's index lists every file written, and each is there; the page links them.
  const nlohmann::json index = nlohmann::json::parse(armap::test::read_text((r.out / "armap.json").string()));
  EXPECT_EQ(index["format"], "armap-ar-map");
  std::vector<std::string> listed;
  for (const auto& f : index["files"]) {
    listed.push_back(f["path"]);
    EXPECT_TRUE(fs::exists(r.out / listed.back())) << listed.back();
  }
  for (const char* name : {"map.ply", "mesh.ply", "trajectory.tum", "rig.yaml", "report.html", "summary.json"}) {
    EXPECT_NE(std::find(listed.begin(), listed.end(), name), listed.end()) << name;
  }
  // Two captures of four lenses: a depth map per lens image, at the image's size.
  EXPECT_EQ(r.summary["depth_maps"]["written"].get<int>(), 8) << r.summary["depth_maps"];
  EXPECT_TRUE(fs::exists(r.out / "depth/1/lens0.png"));
  EXPECT_TRUE(fs::exists(r.out / "images/1/lens0.jpg"));
  const std::string page = armap::test::read_text((r.out / "report.html").string());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("href=\"mesh.ply\""), std::string::npos);
  EXPECT_EQ(pcd.observations, ply.observations);

  std::vector<std::string> stages;
  for (const auto& s : r.summary["stages"]) {
    stages.push_back(s["name"]);
    EXPECT_GE(s["wall_s"].get<double>(), 0.0);
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"odometry", "loops", "optimise", "imu_mount", "images", "map", "outputs",
                                             "mesh", "depth_maps"}));
  // The IMU against the horizontal lidar: estimated over the whole walk, applied, and written as
  // the horizontal lidar's mount beside the tilted one's.
  const nlohmann::json& imu = r.summary["imu_mount"];
  EXPECT_TRUE(imu["applied"].get<bool>()) << imu;
  EXPECT_GT(imu["windows"]["translation"].get<int>(), 100) << imu;
  const std::string mounts = armap::test::read_text((r.out / "mounts.yaml").string());
  EXPECT_NE(mounts.find("id: lidar_h"), std::string::npos) << mounts;
  EXPECT_NE(mounts.find("id: lidar_t"), std::string::npos) << mounts;
  // Every capture (at the walk's stops, inside the trajectory) gets its four lens poses.
  const std::size_t captures = r.summary["images"]["captures"];
  EXPECT_EQ(r.summary["images"]["image_poses"].get<std::size_t>(), 4 * captures) << r.summary["images"];
  EXPECT_EQ(fs::exists(r.out / "image_poses.json"), captures > 0);
  if (captures > 0) {
    // The same poses as a COLMAP text model: world-to-camera, one OPENCV_FISHEYE camera a lens.
    const nlohmann::json poses = nlohmann::json::parse(armap::test::read_text((r.out / "image_poses.json").string()));
    const auto images = armap::io::read_colmap_images((r.out / "colmap/images.txt").string());
    const auto cameras = armap::io::read_colmap_cameras((r.out / "colmap/cameras.txt").string());
    ASSERT_EQ(images.size(), 4 * captures);
    EXPECT_EQ(cameras.size(), 4u);
    EXPECT_EQ(cameras[0].model, "OPENCV_FISHEYE");
    const auto& t = poses["images"][0]["T_map_cam"]["t"];
    const Eigen::Vector3d centre = images[0].T_cam_world.inverse().translation();
    EXPECT_LT((centre - Eigen::Vector3d(t[0], t[1], t[2])).norm(), 1e-9);
  }
  EXPECT_GT(r.summary["peak_rss_mb"].get<double>(), 10.0);
  EXPECT_FALSE(fs::exists(r.out / "sweeps.spool"));  // the scratch file is gone
}

TEST(MapE2e, TruncatedTailMapsWhatIsThereAndSaysSo) {
  const fs::path bundle = copy_of_office("truncated");
  const fs::path pcap = bundle / "lidar.pcap";
  fs::resize_file(pcap, fs::file_size(pcap) / 2 + 17);  // cut mid-record
  const MapRun r = map(bundle, "truncated");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_TRUE(has_flag(r, "input_notices")) << r.summary;
  bool dropped = false;
  for (const auto& n : r.summary["notices"]) dropped |= n.get<std::string>().find("lidar.pcap") != std::string::npos;
  EXPECT_TRUE(dropped) << r.summary["notices"];
  EXPECT_GT(r.summary["sweeps"]["count"].get<int>(), 100);
  EXPECT_LT(r.summary["sweeps"]["count"].get<int>(), 150);
}

// A lens image cut to garbage and another gone (a card error, a copy that failed): the other six
// get their depth maps, the two are named with the reason, the run is flagged, nothing crashes.
TEST(MapE2e, BadLensImagesAreSkippedAndNamed) {
  const fs::path bundle = copy_of_office("bad_images");
  {
    std::ofstream garbage(bundle / "camera/1/lens0.jpg", std::ios::binary | std::ios::trunc);
    garbage << "not a jpeg at all";
  }
  fs::remove(bundle / "camera/2/lens3.jpg");
  const MapRun r = map(bundle, "bad_images", "");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_TRUE(has_flag(r, "lens_images_without_depth")) << r.summary["flags"];
  const nlohmann::json& depth = r.summary["depth_maps"];
  EXPECT_EQ(depth["written"].get<int>(), 6) << depth;
  ASSERT_EQ(depth["skipped"].size(), 2u) << depth;
  EXPECT_NE(depth["skipped"][0].get<std::string>().find("camera/1/lens0.jpg"), std::string::npos) << depth;
  EXPECT_NE(depth["skipped"][1].get<std::string>().find("camera/2/lens3.jpg"), std::string::npos) << depth;
  EXPECT_FALSE(fs::exists(r.out / "depth/1/lens0.png"));
  EXPECT_TRUE(fs::exists(r.out / "depth/1/lens1.png"));
  EXPECT_TRUE(fs::exists(r.out / "report.html"));
}

// A bundle recorded without a capture (the operator never pressed it, or the camera folder was not
// copied): the map, the mesh's place in the run and the index are still written, the run says why
// the AR Map has no images.
TEST(MapE2e, ABundleWithoutCapturesIsMappedAndSaysSo) {
  const fs::path bundle = copy_of_office("no_captures");
  fs::remove_all(bundle / "camera");
  const MapRun r = map(bundle, "no_captures");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_TRUE(r.summary["complete"].get<bool>());
  EXPECT_TRUE(has_flag(r, "no_captures")) << r.summary["flags"];
  EXPECT_EQ(r.summary["images"]["captures"].get<int>(), 0);
  EXPECT_NE(r.summary["images"]["why_none"].get<std::string>().find("no captures"), std::string::npos)
      << r.summary["images"];
  EXPECT_NE(r.command.output.find("images      none: the bundle has no captures"), std::string::npos)
      << r.command.output;
  for (const char* name : {"map.ply", "map.pcd", "trajectory.tum", "armap.json", "report.html", "summary.json"}) {
    EXPECT_TRUE(fs::exists(r.out / name)) << name;
  }
  EXPECT_FALSE(fs::exists(r.out / "depth"));
  EXPECT_FALSE(fs::exists(r.out / "colmap")) << "a COLMAP model without images is no model a localiser can use";
  const nlohmann::json index = nlohmann::json::parse(armap::test::read_text((r.out / "armap.json").string()));
  EXPECT_TRUE(index["images"].empty()) << index["images"];
}

// A capture whose shutter is after the walk's last sweep (a clock that stepped, a capture logged
// as the lidars were unplugged): it gets no pose and is named; the other captures keep theirs.
TEST(MapE2e, ACaptureOutsideTheWalkIsSkippedAndNamed) {
  const fs::path bundle = copy_of_office("late_capture");
  const fs::path log = bundle / "camera/captures.jsonl";
  std::string lines = armap::test::read_text(log.string());
  const nlohmann::json first = nlohmann::json::parse(lines.substr(0, lines.find('\n')));
  nlohmann::json late = first;
  late["capture_id"] = 77;
  late["tst_us"] = first["tst_us"].get<std::int64_t>() + 3'600'000'000LL;  // an hour later
  late["files"] = nlohmann::json::array();
  late["status"] = "no_images";
  {
    std::ofstream f(log, std::ios::app);
    f << late.dump() << "\n";
  }
  const MapRun r = map(bundle, "late_capture");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_TRUE(has_flag(r, "captures_without_pose")) << r.summary["flags"];
  const nlohmann::json& images = r.summary["images"];
  ASSERT_EQ(images["skipped"].size(), 1u) << images;
  const std::string why = images["skipped"][0];
  EXPECT_NE(why.find("capture 77"), std::string::npos) << why;
  EXPECT_NE(why.find("outside the trajectory's time span"), std::string::npos) << why;
  const std::size_t captures = images["captures"];
  EXPECT_EQ(images["image_poses"].get<std::size_t>(), 4 * (captures - 1)) << images;
  EXPECT_TRUE(fs::exists(r.out / "images/1/lens0.jpg"));
}

// The tilted lidar silent for 4 s in the middle of the walk (its MSOP port, 6700 in the rig file,
// cut from lidar.pcap, as a pulled cable would): mapped on the other lidar meanwhile, flagged.
TEST(MapE2e, ALidarSilentForAStretchIsMappedAndFlagged) {
  const fs::path bundle = copy_of_office("lidar_gap");
  const fs::path pcap = bundle / "lidar.pcap";
  const fs::path cut = bundle / "lidar.pcap.cut";
  std::uint64_t dropped = 0;
  {
    armap::io::PcapReader in(pcap.string());
    armap::io::PcapWriter out(cut.string(), in.linktype());
    armap::io::PcapRecord rec;
    armap::io::UdpView udp;
    armap::HostNs first = 0;
    while (in.next(rec)) {
      if (first == 0) first = rec.host_ns;
      const double t = static_cast<double>(rec.host_ns - first) * 1e-9;
      const bool tilted = armap::io::parse_udp_frame(rec.data, in.linktype(), udp, nullptr) && udp.dst.port == 6700;
      if (tilted && t > 10.0 && t < 14.0) {
        ++dropped;
        continue;
      }
      out.write(rec.host_ns, rec.data);
    }
    out.close();
  }
  ASSERT_GT(dropped, 2500U);  // 4 s of 750 packets a second
  fs::rename(cut, pcap);
  const MapRun r = map(bundle, "lidar_gap");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_TRUE(r.summary["complete"].get<bool>());
  EXPECT_TRUE(has_flag(r, "lidar_gap")) << r.summary["flags"];
  EXPECT_LT(ate_rmse(bundle, r), 0.05);
  EXPECT_GT(armap::io::read_ply((r.out / "map.ply").string()).size(), 50'000U);
}

TEST(MapE2e, BundleWithoutImuMapsOnTheLidarsAndIsFlagged) {
  const fs::path bundle = copy_of_office("no_imu");
  fs::remove(bundle / "imu.xbus");
  const MapRun r = map(bundle, "no_imu");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_TRUE(has_flag(r, "no_imu")) << r.summary;
  EXPECT_LT(ate_rmse(bundle, r), 0.10);  // lidar-only odometry: looser (docs/odometry.md)
  EXPECT_FALSE(r.summary["imu_mount"]["applied"].get<bool>());
  EXPECT_EQ(r.summary["imu_mount"]["why_not"], "no IMU samples");
}

TEST(MapE2e, NoLidarDataIsAClearErrorWithASummary) {
  const fs::path bundle = copy_of_office("no_lidar");
  fs::resize_file(bundle / "lidar.pcap", 24);  // the pcap header only
  const MapRun r = map(bundle, "no_lidar");
  EXPECT_EQ(r.command.exit_code, 1) << r.command.output;
  EXPECT_NE(r.command.output.find("0 sweeps"), std::string::npos) << r.command.output;
  ASSERT_TRUE(r.summary.is_object());
  EXPECT_FALSE(r.summary["complete"].get<bool>());
  EXPECT_NE(r.summary["error"].get<std::string>().find("0 sweeps"), std::string::npos);
  EXPECT_FALSE(fs::exists(r.out / "map.ply"));
}

TEST(MapE2e, MissingBundleIsAnError) {
  const MapRun r = map(work_dir() / "does_not_exist", "missing");
  EXPECT_EQ(r.command.exit_code, 1) << r.command.output;
  EXPECT_NE(r.command.output.find("does_not_exist"), std::string::npos) << r.command.output;
}

}  // namespace
