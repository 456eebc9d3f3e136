#include "armap/mapping/lens_poses.hpp"

#include <algorithm>
#include <stdexcept>

namespace armap::mapping {

LensPoses lens_poses(std::span<const TstUs> stamps, std::span<const Pose3d> T_map_base,
                     std::span<const CaptureEvent> captures, const config::CameraConfig& camera, double max_gap_s) {
  if (stamps.size() != T_map_base.size()) throw std::invalid_argument("lens_poses: stamps and poses differ in number");
  LensPoses out;
  const auto max_gap_us = static_cast<TstUs>(max_gap_s * 1e6);
  for (const CaptureEvent& c : captures) {
    const std::string name = "capture " + std::to_string(c.capture_id);
    if (stamps.empty() || c.tst_us < stamps.front() || c.tst_us > stamps.back()) {
      out.skipped.push_back(name + " at " + std::to_string(tst_to_seconds(c.tst_us)) +
                            " s is outside the trajectory's time span");
      continue;
    }
    // The sweeps around the shutter: j - 1 <= t <= j.
    const auto it = std::lower_bound(stamps.begin(), stamps.end(), c.tst_us);
    const std::size_t j = static_cast<std::size_t>(it - stamps.begin());
    Pose3d T = T_map_base[j];
    if (stamps[j] != c.tst_us) {
      if (stamps[j] - stamps[j - 1] > max_gap_us) {
        out.skipped.push_back(name + ": the sweeps around its shutter are " +
                              std::to_string(tst_to_seconds(stamps[j] - stamps[j - 1])) + " s apart");
        continue;
      }
      const double s = static_cast<double>(c.tst_us - stamps[j - 1]) / static_cast<double>(stamps[j] - stamps[j - 1]);
      T = interpolate(T_map_base[j - 1], T_map_base[j], s);
    }
    for (int k = 0; k < 8; ++k) {
      if (!((c.lens_mask >> k) & 1u)) continue;
      // The capture's file of this lens by its name (capture-bundle.md: <capture id>/lens<k>.jpg):
      // a failed lens leaves a gap in `files`, so position says nothing.
      std::string image;
      const std::string stem = "lens" + std::to_string(k) + ".";
      for (const std::string& f : c.files) {
        const std::size_t slash = f.find_last_of('/');
        if (f.compare(slash == std::string::npos ? 0 : slash + 1, stem.size(), stem) == 0) image = f;
      }
      if (static_cast<std::size_t>(k) >= camera.lenses.size()) {
        out.skipped.push_back(name + ": lens bit " + std::to_string(k) + " has no lens in the rig");
        continue;
      }
      const config::LensConfig& lens = camera.lenses[static_cast<std::size_t>(k)];
      out.poses.push_back({c.capture_id, k, lens.id, c.tst_us, image, T * lens.T_base_cam});
    }
  }
  return out;
}

}  // namespace armap::mapping
