// A loop-closure candidate: two submaps that someone claims show the same place, the relative pose
// to start the registration from, and what the odometry says about the pair. The two may differ: a
// place-recognition front end proposes a pose of its own (the bench's deliberately wrong candidates
// place the newer submap at the older one's pose), while the odometry's relative pose and the path
// walked between the two are what the verification checks the result against.
#pragma once

#include <cstddef>
#include <string_view>

#include "armap/submap/submap.hpp"
#include "armap/types/pose.hpp"

namespace armap::loop {

enum class CandidateOrigin {
  kOdometry,          // submap::find_loop_candidates: near in the odometry's map
  kPlaceRecognition,  // proposed from appearance, with its own initial pose
};
std::string_view origin_name(CandidateOrigin origin);  // "odometry", "place_recognition"

struct LoopCandidate {
  std::size_t older = 0, newer = 0;  // Submap::index, older < newer
  Pose3d T_older_newer_initial;      // where the registration starts
  Pose3d T_older_newer_odometry;     // T_map_older^-1 * T_map_newer from the odometry
  double path_between_m = 0;         // walked from the older submap's middle sweep to the newer's
  CandidateOrigin origin = CandidateOrigin::kOdometry;
};

// T_map_older^-1 * T_map_newer.
Pose3d odometry_relative_pose(const submap::Submap& older, const submap::Submap& newer);

// The registration starts from the odometry's relative pose. std::invalid_argument unless
// older.index < newer.index and older.path_m <= newer.path_m.
LoopCandidate odometry_candidate(const submap::Submap& older, const submap::Submap& newer);

// The registration starts from `T_older_newer_initial` (a front end's claim); the odometry's pose
// and path are kept for the checks. Same preconditions, and a finite pose.
LoopCandidate place_recognition_candidate(const submap::Submap& older, const submap::Submap& newer,
                                          const Pose3d& T_older_newer_initial);

}  // namespace armap::loop
