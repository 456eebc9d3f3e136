#include "armap/loop/candidate.hpp"

#include <stdexcept>
#include <string>

namespace armap::loop {

std::string_view origin_name(CandidateOrigin origin) {
  switch (origin) {
    case CandidateOrigin::kOdometry: return "odometry";
    case CandidateOrigin::kPlaceRecognition: return "place_recognition";
  }
  return "unknown";
}

Pose3d odometry_relative_pose(const submap::Submap& older, const submap::Submap& newer) {
  return older.T_map_submap.inverse() * newer.T_map_submap;
}

LoopCandidate odometry_candidate(const submap::Submap& older, const submap::Submap& newer) {
  if (older.index >= newer.index)
    throw std::invalid_argument("loop candidate: older submap " + std::to_string(older.index) +
                                " is not before newer submap " + std::to_string(newer.index));
  if (!(older.path_m <= newer.path_m))
    throw std::invalid_argument("loop candidate: submap " + std::to_string(newer.index) +
                                " lies earlier on the path than submap " + std::to_string(older.index));
  LoopCandidate c;
  c.older = older.index;
  c.newer = newer.index;
  c.T_older_newer_odometry = odometry_relative_pose(older, newer);
  c.T_older_newer_initial = c.T_older_newer_odometry;
  c.path_between_m = newer.path_m - older.path_m;
  c.origin = CandidateOrigin::kOdometry;
  return c;
}

LoopCandidate place_recognition_candidate(const submap::Submap& older, const submap::Submap& newer,
                                          const Pose3d& T_older_newer_initial) {
  if (!pose_finite(T_older_newer_initial)) throw std::invalid_argument("loop candidate: initial pose is not finite");
  LoopCandidate c = odometry_candidate(older, newer);
  c.T_older_newer_initial = T_older_newer_initial;
  c.origin = CandidateOrigin::kPlaceRecognition;
  return c;
}

}  // namespace armap::loop
