// loops.json: a verified candidate survives the round trip field for field, the document counts
// every verdict, and a malformed candidate is an error naming the field.
#include "armap/loop/loops_json.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "loop_test_scenes.hpp"

namespace armap::loop {
namespace {

using namespace armap::loop::testing;

LoopResult verified_room_loop() {
  const Pose3d truth = Pose3d::from_xyz_rpy({1.0, 0.5, 1.2}, 0.02, -0.01, 0.3);
  const gicp::PreparedCloud older = gicp::preprocess(all_points(registration::testing::make_room_with_box(0.05, 0.0)));
  const gicp::PreparedCloud newer = gicp::preprocess(all_points(
      registration::testing::observe(registration::testing::make_room_with_box(0.05, 0.5), truth, 30.0, 0.01, 1, 7)));
  LoopVerifier verifier;
  return verifier.verify(older, newer,
                         odometry_candidate(submap_at(0, Pose3d::identity(), 0.0), submap_at(12, truth, 40.0)));
}

void expect_same_pose(const Pose3d& a, const Pose3d& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-12);
  EXPECT_LT(rotation_angle_between(a.rotation(), b.rotation()), 1e-7);
}

TEST(LoopsJson, AnAcceptedLoopRoundTrips) {
  const LoopResult r = verified_room_loop();
  ASSERT_TRUE(r.accepted());
  const nlohmann::json j = nlohmann::json::parse(to_json(r).dump());
  EXPECT_EQ(j.at("verdict"), "accepted");
  EXPECT_EQ(j.at("origin"), "odometry");
  EXPECT_EQ(j.at("information").size(), 36u);
  EXPECT_EQ(j.at("registration").at("status"), "converged");
  for (const char* key : {"inlier_ratio", "target_overlap", "inlier_rmse_m", "fitness_sum_m2", "fitness_mean_m2",
                          "paper_test_passes", "min_eigenvalue", "min_eigenvalue_per_correspondence",
                          "initial_to_registered", "odometry_correction", "odometry_bound", "ambiguity"})
    EXPECT_TRUE(j.at("signals").contains(key)) << key;

  const LoopResult back = loop_result_from_json(j);
  EXPECT_EQ(back.candidate.older, 0u);
  EXPECT_EQ(back.candidate.newer, 12u);
  EXPECT_EQ(back.candidate.origin, CandidateOrigin::kOdometry);
  EXPECT_EQ(back.candidate.path_between_m, 40.0);
  EXPECT_EQ(back.verdict, Verdict::kAccepted);
  expect_same_pose(back.T_older_newer, r.T_older_newer);
  expect_same_pose(back.candidate.T_older_newer_initial, r.candidate.T_older_newer_initial);
  expect_same_pose(back.candidate.T_older_newer_odometry, r.candidate.T_older_newer_odometry);
  EXPECT_EQ(back.information, r.information);
  const LoopSignals &a = back.signals, &b = r.signals;
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.correspondences, b.correspondences);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.inlier_ratio, b.inlier_ratio);
  EXPECT_EQ(a.target_overlap, b.target_overlap);
  EXPECT_EQ(a.inlier_rmse_m, b.inlier_rmse_m);
  EXPECT_EQ(a.fitness_mean_m2, b.fitness_mean_m2);
  EXPECT_EQ(a.paper_test_passes, b.paper_test_passes);
  EXPECT_EQ(a.min_eigenvalue_per_correspondence, b.min_eigenvalue_per_correspondence);
  EXPECT_NEAR(a.odometry_correction.rotation_rad, b.odometry_correction.rotation_rad, 1e-15);
  EXPECT_NEAR(a.odometry_bound.translation_m, b.odometry_bound.translation_m, 1e-15);
  EXPECT_EQ(a.ambiguity.tested, b.ambiguity.tested);
  EXPECT_EQ(a.ambiguity.starts, b.ambiguity.starts);
  EXPECT_EQ(a.ambiguity.best_alternative_inlier_share, b.ambiguity.best_alternative_inlier_share);
}

TEST(LoopsJson, ARejectedLoopHasNoInformationAndTheDocumentCountsVerdicts) {
  LoopResult good = verified_room_loop();
  LoopResult bad = good;
  bad.verdict = Verdict::kOdometryInconsistent;
  bad.information.setZero();
  bad.candidate.origin = CandidateOrigin::kPlaceRecognition;
  const nlohmann::json jb = to_json(bad);
  EXPECT_FALSE(jb.contains("information"));
  EXPECT_EQ(loop_result_from_json(jb).verdict, Verdict::kOdometryInconsistent);
  EXPECT_EQ(loop_result_from_json(jb).candidate.origin, CandidateOrigin::kPlaceRecognition);

  const std::vector<LoopResult> all{good, bad, bad};
  const nlohmann::json doc = nlohmann::json::parse(loops_json_text(all, VerifierParams{}));
  EXPECT_EQ(doc.at("format"), "armap-loops");
  EXPECT_EQ(doc.at("version"), 1);
  EXPECT_EQ(doc.at("counts").at("candidates"), 3);
  EXPECT_EQ(doc.at("counts").at("accepted"), 1);
  EXPECT_EQ(doc.at("counts").at("by_verdict").at("odometry_inconsistent"), 2);
  EXPECT_EQ(doc.at("candidates").size(), 3u);
  EXPECT_TRUE(doc.at("params").contains("drift"));
}

TEST(LoopsJson, AMalformedCandidateNamesTheField) {
  nlohmann::json j = to_json(verified_room_loop());
  const auto error_of = [](const nlohmann::json& x) {
    try {
      loop_result_from_json(x);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json missing = j;
  missing["signals"].erase("inlier_rmse_m");
  EXPECT_EQ(error_of(missing), "loops.json: candidate.signals.inlier_rmse_m is missing");
  nlohmann::json verdict = j;
  verdict["verdict"] = "probably";
  EXPECT_EQ(error_of(verdict), "loops.json: candidate.verdict 'probably' is not a verdict");
  nlohmann::json pose = j;
  pose["registered_T_older_newer"]["q"] = {0, 0, 1};
  EXPECT_EQ(error_of(pose), "loops.json: candidate.registered_T_older_newer.q is not an array of 4 numbers");
  nlohmann::json info = j;
  info["information"].erase(0);
  EXPECT_EQ(error_of(info), "loops.json: candidate.information is not an array of 36 numbers");
}

}  // namespace
}  // namespace armap::loop
