// render_lens against hand-worked cases: a plane in front of a lens (the range of the centre pixel
// and of off-axis pixels equals the analytic one to within a millimetre; a tilted lens over the
// whole image), pixels outside the field of view black with no depth, rays that leave the scene
// coloured as sky but without depth, a person in front of the lens at the shutter instant and not
// at another, and the image the same whatever the threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "armap/sim/camera/lens_renderer.hpp"
#include "armap/sim/camera/lens_rays.hpp"
#include "armap/sim/camera/scene_shader.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/types/kannala_brandt.hpp"

namespace armap::sim {
namespace {

// The rig's nominal lens (rig.md) at a quarter of its size: 576 x 960.
config::LensConfig quarter_lens() {
  config::LensConfig lens;
  lens.id = "cam0";
  lens.width = 2304;
  lens.height = 3840;
  lens.intrinsics = {930.0, 930.0, 1152.0, 1920.0, 0.02, -0.01, 0.003, -0.0005};
  return scaled_lens(lens, 0.25);
}

// One plane n . p = d, a square of 100 m side, material "paint".
Scene plane_scene(const Eigen::Vector3d& n, double d) {
  Scene s;
  s.name = "plane";
  s.materials.push_back({"paint", 80.0});
  const Eigen::Vector3d c = d * n;
  const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
  for (int k = 0; k < 4; ++k) {
    const double sa = (k == 0 || k == 3) ? -50.0 : 50.0, sb = k < 2 ? -50.0 : 50.0;
    s.mesh.vertices.push_back((c + sa * a + sb * b).cast<float>());
  }
  s.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.mesh.triangle_material = {0, 0};
  s.mesh.triangle_visible = {1, 1};
  return s;
}

// A lens whose optical axis (z) points along world +x, x right (world -y), y down (world -z).
Pose3d lens_looking_along_x(const Eigen::Vector3d& at) {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return Pose3d(R, at);
}

std::size_t index(const LensRays& rays, int u, int v) {
  return static_cast<std::size_t>(v) * static_cast<std::size_t>(rays.width()) + static_cast<std::size_t>(u);
}

struct PlaneWorld {
  Scene scene;
  PeopleModel people;
  RayCaster caster;
  SceneShader shader;
  PlaneWorld(const Eigen::Vector3d& n, double d, const std::vector<PersonSpec>& persons = {})
      : scene(plane_scene(n, d)), people(persons), caster(scene, people), shader(scene, people, 1) {}
};

TEST(LensRenderer, ThePlaneInFrontHasTheAnalyticRangeAtTheCentreAndOffAxis) {
  const config::LensConfig lens = quarter_lens();
  ASSERT_EQ(lens.width, 576);
  ASSERT_EQ(lens.height, 960);
  const LensRays rays(lens.intrinsics, lens.width, lens.height);
  const Eigen::Vector3d origin(0.2, -0.1, 1.4);
  PlaneWorld w(Eigen::Vector3d::UnitX(), 3.2);  // the plane x = 3.2: 3 m along the optical axis
  const LensImage img = render_lens(w.caster, rays, w.shader, {lens_looking_along_x(origin), 0.0, 1.0});
  ASSERT_EQ(img.range_mm.size(), 576u * 960u);
  // The principal point (288, 480) is a pixel centre: its ray is the optical axis.
  EXPECT_EQ(img.range_mm[index(rays, 288, 480)], 3000);
  // Off axis, by hand: the ray of pixel (u, v) meets x = 3.2 at 3 / ray.z.
  const FisheyeModel model(lens.intrinsics);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{400, 480}, {288, 700}, {100, 300}, {470, 760}, {60, 480}}) {
    const std::optional<Eigen::Vector3d> ray = model.unproject(Eigen::Vector2d(u, v));
    ASSERT_TRUE(ray) << u << " " << v;
    ASSERT_GT(ray->z(), 0.05) << u << " " << v;
    const double expected_mm = 3000.0 / ray->z();
    EXPECT_NEAR(img.range_mm[index(rays, u, v)], expected_mm, 1.0) << "pixel " << u << " " << v;
  }
  // (288, 0): theta_d = 480 / 232.5 = 2.06 rad is beyond the field of view (2.04): black, no depth.
  EXPECT_FALSE(rays.valid(index(rays, 288, 0)));
  EXPECT_EQ(img.range_mm[index(rays, 288, 0)], 0);
  EXPECT_EQ(img.rgb[index(rays, 288, 0) * 3], 0);
  // (288, 20): inside the field of view but 117 deg from the axis, looking back: nothing to hit.
  // Sky colour, no depth.
  const std::optional<Eigen::Vector3d> back = model.unproject(Eigen::Vector2d(288, 20));
  ASSERT_TRUE(back);
  ASSERT_LT(back->z(), 0.0);
  EXPECT_EQ(img.range_mm[index(rays, 288, 20)], 0);
  EXPECT_GT(img.rgb[index(rays, 288, 20) * 3 + 2], 100);
}

TEST(LensRenderer, ATiltedLensSeesThePlaneAtTheAnalyticRangeInEveryPixel) {
  const config::LensConfig lens = quarter_lens();
  const LensRays rays(lens.intrinsics, lens.width, lens.height);
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.81).normalized();
  const double d = 2.5;
  PlaneWorld w(n, d);
  // The lens 1.1 m off the plane's origin side, its axis 35 deg off the plane's normal, rolled.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.6, -n.unitOrthogonal()) * Eigen::AngleAxisd(0.4, n)).toRotationMatrix() *
                            Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
  const Eigen::Vector3d origin = (d - 1.1) * n + Eigen::Vector3d(0.05, 0.02, -0.03);
  const Pose3d T(R, origin);
  const LensImage img = render_lens(w.caster, rays, w.shader, {T, 0.0, 1.0});
  const FisheyeModel model(lens.intrinsics);
  int checked = 0, hits = 0;
  double worst_mm = 0.0;
  for (int v = 0; v < lens.height; v += 7) {
    for (int u = 0; u < lens.width; u += 7) {
      const std::optional<Eigen::Vector3d> ray = model.unproject(Eigen::Vector2d(u, v));
      const std::uint16_t got = img.range_mm[index(rays, u, v)];
      if (!ray) {
        EXPECT_EQ(got, 0);
        continue;
      }
      const Eigen::Vector3d dir = R * *ray;
      const double s = (d - n.dot(origin)) / n.dot(dir);  // plane ahead along the ray when s > 0
      ++checked;
      if (!(s > 0.0)) {
        EXPECT_EQ(got, 0) << u << " " << v;  // the plane is behind the ray
        continue;
      }
      if (s > 40.0) continue;  // towards the square's edges (50 m from its centre) and depth's end
      ++hits;
      worst_mm = std::max(worst_mm, std::abs(got - s * 1000.0));
    }
  }
  EXPECT_GT(hits, 4000);
  EXPECT_GT(checked, hits);
  EXPECT_LE(worst_mm, 1.0);
}

TEST(LensRenderer, PixelsOutsideTheFieldOfViewAreBlackAndOnlyThey) {
  const config::LensConfig lens = quarter_lens();
  const LensRays rays(lens.intrinsics, lens.width, lens.height);
  PlaneWorld w(Eigen::Vector3d::UnitX(), 3.2);
  const LensImage img = render_lens(w.caster, rays, w.shader, {lens_looking_along_x({0.2, -0.1, 1.4}), 0.0, 1.0});
  std::size_t black = 0, outside = 0;
  for (std::size_t i = 0; i < img.range_mm.size(); ++i) {
    const bool is_black = img.rgb[3 * i] == 0 && img.rgb[3 * i + 1] == 0 && img.rgb[3 * i + 2] == 0;
    black += is_black ? 1 : 0;
    if (!rays.valid(i)) {
      ++outside;
      EXPECT_TRUE(is_black) << i;
      EXPECT_EQ(img.range_mm[i], 0) << i;
    }
  }
  EXPECT_EQ(black, outside);  // nothing inside the field of view renders as pure black
  EXPECT_EQ(outside, img.range_mm.size() - rays.valid_count());
  EXPECT_GT(outside, 10000u);  // the corners of the 3:5 image lie beyond the 126 deg of the model
  EXPECT_EQ(img.rays, rays.valid_count());
  EXPECT_GT(img.hits, img.rays / 3);
  EXPECT_LT(img.hits, img.rays);
}

TEST(LensRenderer, APersonAppearsWhereTheyAreAtTheShutterInstant) {
  // A person 0.25 m in radius walking along y at x = 2 at 1 m/s, on the lens's axis at t = 3 s.
  PersonSpec p;
  p.id = "walker";
  p.radius_m = 0.25;
  p.height_m = 1.8;
  p.speed_m_s = 1.0;
  p.path = {{2.0, -3.1}, {2.0, 20.0}};
  PlaneWorld w(Eigen::Vector3d::UnitX(), 3.2, {p});
  const config::LensConfig lens = quarter_lens();
  const LensRays rays(lens.intrinsics, lens.width, lens.height);
  const Pose3d T = lens_looking_along_x({0.2, -0.1, 1.4});
  const LensImage at_axis = render_lens(w.caster, rays, w.shader, {T, 3.0, 1.0});
  const LensImage later = render_lens(w.caster, rays, w.shader, {T, 15.0, 1.0});
  const std::size_t centre = index(rays, 288, 480);
  // At t = 3 s the person's centre is at (2, -0.1): the axis meets its near side at x = 1.75.
  EXPECT_EQ(at_axis.range_mm[centre], 1550);
  EXPECT_EQ(later.range_mm[centre], 3000);  // gone by t = 15 s: the wall again
  const int dr = at_axis.rgb[centre * 3] - later.rgb[centre * 3], dg = at_axis.rgb[centre * 3 + 1] - later.rgb[centre * 3 + 1];
  EXPECT_GT(std::abs(dr) + std::abs(dg), 20) << "the person's colour is not the wall's";
}

TEST(LensRenderer, TheImageIsTheSameOnOneThreadOrSeveralAndTheExposureScalesIt) {
  const config::LensConfig lens = quarter_lens();
  const LensRays rays(lens.intrinsics, lens.width, lens.height);
  PlaneWorld w(Eigen::Vector3d(1.0, 0.2, -0.3).normalized(), 3.0);
  const Pose3d T = lens_looking_along_x({0.0, 0.0, 1.0});
  const LensImage one = render_lens(w.caster, rays, w.shader, {T, 0.0, 1.0});
  // Pieces of 7 tile rows, run back to front.
  const RangeRunner backwards = [](std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) {
    for (std::size_t end = n; end > 0;) {
      const std::size_t begin = end >= 7 ? end - 7 : 0;
      f(begin, end);
      end = begin;
    }
  };
  const LensImage pieces = render_lens(w.caster, rays, w.shader, {T, 0.0, 1.0}, backwards);
  EXPECT_TRUE(one.rgb == pieces.rgb);
  EXPECT_TRUE(one.range_mm == pieces.range_mm);
  EXPECT_EQ(one.hits, pieces.hits);
  // Into a buffer that held something else, outside the field of view too: every pixel is
  // written again.
  LensImage reused = render_lens(w.caster, rays, w.shader, {lens_looking_along_x({0.5, 0.3, 2.0}), 0.0, 1.3});
  std::fill(reused.rgb.begin(), reused.rgb.end(), std::uint8_t{0xAB});
  std::fill(reused.range_mm.begin(), reused.range_mm.end(), std::uint16_t{0xABCD});
  render_lens_into(w.caster, rays, w.shader, {T, 0.0, 1.0}, reused);
  EXPECT_TRUE(reused.rgb == one.rgb);
  EXPECT_TRUE(reused.range_mm == one.range_mm);
  const LensImage darker = render_lens(w.caster, rays, w.shader, {T, 0.0, 0.8});
  EXPECT_TRUE(one.range_mm == darker.range_mm);
  double sum_one = 0, sum_dark = 0;
  for (std::size_t i = 0; i < one.rgb.size(); ++i) {
    sum_one += one.rgb[i];
    sum_dark += darker.rgb[i];
  }
  EXPECT_LT(sum_dark, 0.95 * sum_one);
}

TEST(LensRenderer, RangeToMillimetresFollowsTheDepthConvention) {
  EXPECT_EQ(range_to_mm(1.2344), 1234);
  EXPECT_EQ(range_to_mm(1.2346), 1235);
  EXPECT_EQ(range_to_mm(65.535), 65535);
  EXPECT_EQ(range_to_mm(65.5356), 0);  // beyond what 16 bits of millimetres hold
  EXPECT_EQ(range_to_mm(0.0), 0);
  EXPECT_EQ(range_to_mm(std::nan("")), 0);
}

TEST(LensRays, ScaledLensScalesSizeAndIntrinsicsAndRefusesBadScales) {
  config::LensConfig lens;
  lens.id = "cam2";
  lens.width = 2304;
  lens.height = 3840;
  lens.intrinsics = {930.0, 931.0, 1152.0, 1920.0, 0.02, -0.01, 0.003, -0.0005};
  const config::LensConfig half = scaled_lens(lens, 0.5);
  EXPECT_EQ(half.width, 1152);
  EXPECT_EQ(half.height, 1920);
  EXPECT_DOUBLE_EQ(half.intrinsics.fx, 465.0);
  EXPECT_DOUBLE_EQ(half.intrinsics.fy, 465.5);
  EXPECT_DOUBLE_EQ(half.intrinsics.cx, 576.0);
  EXPECT_DOUBLE_EQ(half.intrinsics.cy, 960.0);
  EXPECT_DOUBLE_EQ(half.intrinsics.k1, 0.02);
  EXPECT_DOUBLE_EQ(half.intrinsics.k4, -0.0005);
  EXPECT_EQ(scaled_lens(lens, 1.0).width, 2304);
  EXPECT_THROW(scaled_lens(lens, 0.0), std::invalid_argument);
  EXPECT_THROW(scaled_lens(lens, 1.5), std::invalid_argument);
  EXPECT_THROW(scaled_lens(lens, std::nan("")), std::invalid_argument);
  EXPECT_THROW(scaled_lens(lens, 1e-5), std::invalid_argument);  // rounds to no pixels
  // Every ray of the table is FisheyeModel::unproject's at the pixel centre.
  const config::LensConfig small = scaled_lens(lens, 0.05);
  const LensRays rays(small.intrinsics, small.width, small.height);
  const FisheyeModel model(small.intrinsics);
  for (int v = 0; v < small.height; ++v) {
    for (int u = 0; u < small.width; ++u) {
      const std::optional<Eigen::Vector3d> r = model.unproject(Eigen::Vector2d(u, v));
      const std::size_t i = index(rays, u, v);
      ASSERT_EQ(rays.valid(i), r.has_value());
      if (r) {
        EXPECT_LT((rays.ray(i).cast<double>() - *r).norm(), 1e-6);
      }
    }
  }
}

}  // namespace
}  // namespace armap::sim
