// Pairing estimated poses with ground truth at the same instant.
#pragma once

#include <span>
#include <vector>

#include "armap/eval/trajectory.hpp"

namespace armap::eval {

// Pairs each estimated pose with the reference interpolated at its time (translation linear,
// rotation slerp; the simulator writes ground truth at 200 Hz, so interpolation error is far below
// any odometry error). A pose is dropped when it lies outside the reference's time range or
// farther than max_gap_s from the reference sample on either side (a hole in the reference would
// otherwise be bridged by a straight line). Both inputs must have strictly increasing times
// (EvalError naming the input and pose otherwise); max_gap_s must be positive.
std::vector<PosePair> associate(std::span<const StampedPose> est, std::span<const StampedPose> ref,
                                double max_gap_s = 0.02);

}  // namespace armap::eval
