// Least-squares similarity between corresponding point sets (Umeyama 1991, "Least-squares
// estimation of transformation parameters between two point patterns", eqs. 40-42), the
// alignment evo uses for `evo_ape -a` (SE(3)) and `-as` (Sim(3)).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"
#include "armap/eval/trajectory.hpp"

namespace armap::eval {

// p_dst = scale * (T.rotation() * p_src) + T.translation().
struct Alignment {
  Pose3d T;
  double scale = 1.0;
};

enum class AlignMode { kNone, kSE3, kSim3 };

// "none" | "se3" | "sim3"; EvalError otherwise.
AlignMode parse_align_mode(const std::string& text);
const char* align_mode_name(AlignMode mode);

// Umeyama 1991: the similarity that maps src onto dst in the least-squares sense (rotation with
// det +1 even when the best orthogonal fit is a reflection; scale fixed at 1 unless with_scale).
// EvalError for different sizes, fewer than 3 points, non-finite coordinates, all points at one
// spot, or collinear points (rotation about the line is then undetermined).
Alignment umeyama(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst, bool with_scale);

Eigen::Vector3d apply(const Alignment& a, const Eigen::Vector3d& p);
// The pose moved as a rigid body: position through the similarity, orientation rotated by T.
Pose3d apply(const Alignment& a, const Pose3d& pose);

// Umeyama of the estimate's positions onto the reference's (identity for kNone).
Alignment align_pairs(std::span<const PosePair> pairs, AlignMode mode);
// Pairs with the estimate moved by the alignment (the reference untouched).
std::vector<PosePair> apply_alignment(std::span<const PosePair> pairs, const Alignment& a);

}  // namespace armap::eval
