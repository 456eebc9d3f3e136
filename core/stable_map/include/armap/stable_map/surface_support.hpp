// Surface support for the stable map's low-count voxels (FusionParams::support_radius_voxels).
//
// Eq. 10's tau drops every voxel that tau or fewer scans saw. Beyond a few metres that is much of
// a wall or a floor: the RS-16's rings are 2 deg apart and sweep over a surface as the operator
// walks, so each 5 cm voxel is hit by one or two scans although the surface is seen for seconds.
// A person walking by leaves voxels seen once too, and is locally as flat as a wall (a 0.25 m
// cylinder seen head-on over 15 cm). What tells them apart is the neighbourhood and its time:
// a glimpsed wall voxel lies on the plane of the voxels around it and that neighbourhood was hit
// over seconds as the walk went on, while a person fills a neighbourhood for a fraction of a
// second; and a level plane is never a person (people are upright; a foot is 5 cm or more above
// the floor's plane); nor is anything more than people's height above the floor under the walk
// (walk_floor.hpp): a ceiling glimpsed through a door needs no span either.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/stable_map/map_fusion.hpp"

namespace armap::stable_map {

inline bool surface_support_on(const FusionParams& p) {
  return p.policy == Policy::kStable && p.support_radius_voxels > 0;
}

// Drops the low-count points of `map` (MapPoint::low_count) that no plane supports. A plane is
// fitted (PCA) to the other points in the cube of support_radius_voxels around the point's voxel:
// first those output for their count (or supported in an earlier pass), then all of them. It
// supports when it has at least support_min_voxels points, an RMS thickness of at most
// support_max_thickness_m and a spread along the plane of at least twice that (not a line), the
// point lies within support_max_offset_m of it, and it is level (normal within support_level_deg
// of z), or the point is more than support_people_height_m above the floor under the walk (walk:
// the sensor's positions, MapFusion::walk(); empty: no such rule), or its points with the
// candidate were hit over at least support_min_span_scans scans.
// Up to support_passes passes, each on the previous passes' verdicts. Order kept; deterministic.
// run: optional, splits [0, n) into ranges and calls f(begin, end) on each, on threads of the
// caller's choosing (the verdicts of one pass are independent); empty: one range, this thread.
SupportReport keep_supported(std::vector<MapPoint>& map, const FusionParams& params,
                             std::span<const Eigen::Vector3f> walk = {}, const RangeRunner& run = {});

}  // namespace armap::stable_map
