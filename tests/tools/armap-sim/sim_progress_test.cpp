// What armap-sim's bar is drawn from: run_scan_simulation reports every stage in order, the
// share of the run grows monotonically to 1, and the ground-truth map (once silent) and the lens
// images have their shares.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/sim/scan/scan_simulation.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::sim {
namespace {

struct Report {
  std::string stage, unit;
  double amount, fraction;
};

std::vector<Report> run(bool with_map, const std::string& out, double duration_s = 3.0) {
  ScanSimulationOptions opt;
  opt.duration_s = duration_s;
  opt.image_scale = 0.1;
  opt.out_dir = out;
  opt.write_map = with_map;
  opt.map_spacing_m = 0.05;
  std::vector<Report> reports;
  opt.progress = [&](const ScanProgress& p) { reports.push_back({p.stage, p.unit, p.amount, p.run_fraction}); };
  run_scan_simulation(opt);
  return reports;
}

TEST(SimProgress, EveryStageInOrderUpToTheWholeRun) {
  const test::ScratchDir dir("armap_sim_progress");
  const std::vector<Report> r = run(true, dir.path("b"));
  ASSERT_FALSE(r.empty());
  std::vector<std::string> stages;
  for (const Report& x : r) {
    if (stages.empty() || stages.back() != x.stage) stages.push_back(x.stage);
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"world", "imu+can", "lidars", "camera", "ground truth", "map"}));
  for (std::size_t i = 1; i < r.size(); ++i) EXPECT_GE(r[i].fraction, r[i - 1].fraction) << i;
  EXPECT_DOUBLE_EQ(r.back().fraction, 1.0);
  // Lidars: once per simulated second, amount in simulated seconds.
  int lidar_reports = 0;
  for (const Report& x : r) {
    if (x.stage != "lidars") continue;
    ++lidar_reports;
    EXPECT_EQ(x.unit, "sim-s");
  }
  EXPECT_EQ(lidar_reports, 3);
  // The map has a share of the bar: the run is not "done" when the lidars are.
  double after_truth = 0;
  for (const Report& x : r) {
    if (x.stage == "ground truth") after_truth = x.fraction;
  }
  EXPECT_LT(after_truth, 0.999);
  EXPECT_EQ(r.back().stage, "map");
  EXPECT_GT(r.back().amount, 10000.0);
  EXPECT_EQ(r.back().unit, "samples");
}

TEST(SimProgress, WithoutAMapTheTruthStageEndsTheRun) {
  const test::ScratchDir dir("armap_sim_progress");
  const std::vector<Report> r = run(false, dir.path("b"));
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.back().stage, "ground truth");
  EXPECT_DOUBLE_EQ(r.back().fraction, 1.0);
  for (const Report& x : r) EXPECT_NE(x.stage, "map");
}

TEST(SimProgress, TheCameraReportsEachCaptureInImages) {
  // Office seed 1 has its first capture 4.4 s in: one capture of four lens images.
  const test::ScratchDir dir("armap_sim_progress");
  const std::vector<Report> r = run(false, dir.path("b"), 5.5);
  std::vector<Report> camera;
  double before = 0.0;
  for (const Report& x : r) {
    if (x.stage == "camera") camera.push_back(x);
    if (x.stage == "lidars") before = x.fraction;
  }
  ASSERT_EQ(camera.size(), 2u);  // the capture, then the stage's end
  EXPECT_EQ(camera[0].unit, "images");
  EXPECT_DOUBLE_EQ(camera[0].amount, 4.0);
  EXPECT_GT(camera[0].fraction, before);  // the images have a share of the bar
}

}  // namespace
}  // namespace armap::sim
