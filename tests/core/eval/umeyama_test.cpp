// Umeyama alignment: exact recovery of known SE(3)/Sim(3) transforms, independence of point order,
// least-squares optimality under noise, and clear errors for degenerate point sets.
#include "armap/eval/umeyama.hpp"

#include <algorithm>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "trajectory_fixtures.hpp"

namespace armap::eval {
namespace {

using test::random_pose;
using test::random_vector;

// Points within +-10 m and double arithmetic: a recovered transform agrees to ~1e-14 relative;
// 1e-9 leaves margin for ill-conditioned random draws and still fails on any real mistake.
constexpr double kTol = 1e-9;

std::vector<Eigen::Vector3d> random_points(std::mt19937& rng, std::size_t n) {
  std::vector<Eigen::Vector3d> pts;
  for (std::size_t k = 0; k < n; ++k) pts.push_back(random_vector(rng, 10.0));
  return pts;
}

std::vector<Eigen::Vector3d> transformed(const std::vector<Eigen::Vector3d>& src, const Alignment& a) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : src) out.push_back(apply(a, p));
  return out;
}

void expect_same(const Alignment& got, const Alignment& want) {
  EXPECT_LT(rotation_angle_between(got.T.rotation(), want.T.rotation()), kTol);
  EXPECT_LT((got.T.translation() - want.T.translation()).norm(), kTol);
  EXPECT_NEAR(got.scale, want.scale, kTol * want.scale);
}

TEST(Umeyama, RecoversRandomSe3FromNoiselessPoints) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const std::size_t n = 3 + seed % 30;  // from the minimum 3 points up
    const auto src = random_points(rng, n);
    const Alignment truth{random_pose(rng, 50.0), 1.0};
    expect_same(umeyama(src, transformed(src, truth), false), truth);
  }
}

TEST(Umeyama, RecoversRandomSim3FromNoiselessPoints) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const auto src = random_points(rng, 3 + seed % 30);
    const Alignment truth{random_pose(rng, 50.0), std::uniform_real_distribution<double>(0.2, 5.0)(rng)};
    expect_same(umeyama(src, transformed(src, truth), true), truth);
  }
}

TEST(Umeyama, RecoversTransformOfPlanarPoints) {
  // A walk on a flat floor: all points in one plane (Sigma has rank 2, still a unique rotation).
  std::mt19937 rng(7);
  std::vector<Eigen::Vector3d> src;
  for (int k = 0; k < 20; ++k) src.push_back({random_vector(rng, 10.0).x(), random_vector(rng, 10.0).y(), 0.0});
  const Alignment truth{random_pose(rng, 5.0), 1.0};
  expect_same(umeyama(src, transformed(src, truth), false), truth);
}

TEST(Umeyama, IsInvariantToPointOrder) {
  for (unsigned seed = 1; seed <= 50; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    auto src = random_points(rng, 25);
    auto dst = transformed(src, {random_pose(rng, 5.0), 1.3});
    for (auto& p : dst) p += random_vector(rng, 0.2);  // noise, so the fit is a real compromise
    const Alignment before = umeyama(src, dst, true);
    std::vector<std::size_t> order(src.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<Eigen::Vector3d> src2, dst2;
    for (const std::size_t k : order) {
      src2.push_back(src[k]);
      dst2.push_back(dst[k]);
    }
    expect_same(umeyama(src2, dst2, true), before);
  }
}

double cost(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, const Alignment& a) {
  double c = 0;
  for (std::size_t k = 0; k < src.size(); ++k) c += (apply(a, src[k]) - dst[k]).squaredNorm();
  return c;
}

TEST(Umeyama, IsALeastSquaresMinimumUnderNoise) {
  // Any small change of rotation, translation or scale must not lower the summed squared residual.
  for (unsigned seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const auto src = random_points(rng, 40);
    auto dst = transformed(src, {random_pose(rng, 5.0), 0.8});
    for (auto& p : dst) p += random_vector(rng, 0.5);
    for (const bool with_scale : {false, true}) {
      const Alignment best = umeyama(src, dst, with_scale);
      const double c0 = cost(src, dst, best);
      for (int trial = 0; trial < 20; ++trial) {
        Alignment moved = best;
        const Eigen::Quaterniond dq = so3_exp(random_vector(rng, 1e-3));
        moved.T = Pose3d(dq * best.T.rotation(), best.T.translation() + random_vector(rng, 1e-3));
        if (with_scale) moved.scale *= 1.0 + random_vector(rng, 1e-3).x();
        EXPECT_GE(cost(src, dst, moved), c0 * (1.0 - 1e-12));
      }
    }
  }
}

TEST(Umeyama, MirroredPointsStillGiveAProperRotation) {
  // The best orthogonal fit of a mirror image is a reflection; Umeyama's S (eq. 43) keeps det = +1.
  std::mt19937 rng(3);
  const auto src = random_points(rng, 10);
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.push_back({-p.x(), p.y(), p.z()});
  const Alignment a = umeyama(src, dst, true);
  EXPECT_NEAR(a.T.rotation_matrix().determinant(), 1.0, 1e-12);
  EXPECT_GT(a.scale, 0.0);
}

TEST(Umeyama, HandComputedSquare) {
  // src: unit square corners around the origin. dst: the square rotated +90 deg about z (x -> y,
  // y -> -x), scaled by 2 and shifted by (1, 2, 3):
  //   ( 0.5, 0.5) -> 2*(-0.5, 0.5) + (1,2) = (0, 3)      (-0.5, 0.5) -> 2*(-0.5,-0.5) + (1,2) = (0, 1)
  //   (-0.5,-0.5) -> 2*( 0.5,-0.5) + (1,2) = (2, 1)      ( 0.5,-0.5) -> 2*( 0.5, 0.5) + (1,2) = (2, 3)
  // Without scale the best rigid fit keeps the centre (1,2,3) and the rotation; scale stays 1.
  const std::vector<Eigen::Vector3d> src{{0.5, 0.5, 0}, {-0.5, 0.5, 0}, {-0.5, -0.5, 0}, {0.5, -0.5, 0}};
  const std::vector<Eigen::Vector3d> dst{{0, 3, 3}, {0, 1, 3}, {2, 1, 3}, {2, 3, 3}};
  const Alignment sim = umeyama(src, dst, true);
  EXPECT_NEAR(sim.scale, 2.0, 1e-12);
  EXPECT_NEAR(test::deg(so3_log(sim.T.rotation()).z()), 90.0, 1e-9);
  EXPECT_LT((sim.T.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  const Alignment rigid = umeyama(src, dst, false);
  EXPECT_EQ(rigid.scale, 1.0);
  EXPECT_NEAR(test::deg(so3_log(rigid.T.rotation()).z()), 90.0, 1e-9);
  EXPECT_LT((rigid.T.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(Umeyama, DegenerateInputsAreClearErrors) {
  const std::vector<Eigen::Vector3d> two{{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(umeyama(two, two, false), EvalError);
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5}};
  try {
    umeyama(line, line, false);
    ADD_FAILURE() << "collinear points accepted";
  } catch (const EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(umeyama(same, same, true), EvalError);
  const std::vector<Eigen::Vector3d> tri{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Eigen::Vector3d> four{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_THROW(umeyama(tri, four, false), EvalError);
  auto bad = tri;
  bad[1].y() = std::nan("");
  EXPECT_THROW(umeyama(bad, tri, false), EvalError);
  EXPECT_THROW(umeyama(tri, bad, false), EvalError);
}

TEST(AlignMode, ParsesTheToolsNames) {
  EXPECT_EQ(parse_align_mode("none"), AlignMode::kNone);
  EXPECT_EQ(parse_align_mode("se3"), AlignMode::kSE3);
  EXPECT_EQ(parse_align_mode("sim3"), AlignMode::kSim3);
  EXPECT_THROW(parse_align_mode("SE3x"), EvalError);
  for (const AlignMode m : {AlignMode::kNone, AlignMode::kSE3, AlignMode::kSim3}) {
    EXPECT_EQ(parse_align_mode(align_mode_name(m)), m);
  }
}

}  // namespace
}  // namespace armap::eval
