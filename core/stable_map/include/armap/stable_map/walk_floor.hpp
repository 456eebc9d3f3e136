// The floor under the walk, found in the map itself, for one fact the surface support uses about
// people: nothing of a person is more than about 2 m above the floor they walk on. A low-count
// plane higher up (a ceiling or the top of a wall glimpsed through a door while walking past)
// therefore needs no time span to tell it from a person, as a level plane needs none.
//
// The sensor's positions (one per sweep, MapFusion::walk()) are thinned to stations every
// station_spacing_m of walk; under each, the well-seen voxels within radius_m horizontally and
// min_below_m..max_below_m below are binned by height, and the fullest bin (the lower on a tie)
// is the floor there when it holds min_voxels. A point's height above the floor is taken at the
// station nearest to it in 3-D, so a room seen through a door gets the corridor's floor, and the
// walk up a stair carries its floor with it. Not seen: a level above the walk's (a balcony or a
// mezzanine the walk never stood on) reads as high above the floor (core/stable_map/README.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "armap/stable_map/map_fusion.hpp"

namespace armap::stable_map {

struct WalkFloorParams {
  double station_spacing_m = 0.5;  // one floor per this much walk
  double radius_m = 0.6;           // the floor's voxels within this horizontal distance of the station
  double min_below_m = 0.5;        // the floor lies at least this far below the sensor ...
  double max_below_m = 3.0;        // ... and at most this far (a backpack's mast: 1.5-2 m)
  std::size_t min_voxels = 20;     // well-seen voxels in the floor's height bin (a 0.6 m disc holds ~450)
};

class WalkFloor {
 public:
  WalkFloor() = default;
  // walk: the sensor's positions in order, map frame; map: voxels, of which only the well-seen ones
  // (not MapPoint::low_count) count as floor. voxel_m: the floor's height bins.
  WalkFloor(std::span<const Eigen::Vector3f> walk, std::span<const MapPoint> map, double voxel_m,
            const WalkFloorParams& params = {});

  // p's height above the floor of the station nearest to p; nullopt when no station found a floor.
  std::optional<float> height_above_floor(const Eigen::Vector3f& p) const;

  std::size_t stations() const { return stations_asked_; }  // stations the walk gave
  std::size_t stations_with_floor() const { return station_.size(); }
  // The median height of the sensor above the floor under it (0 when none was found): on a
  // backpack, the mast's height, which a field engineer can check with a tape.
  double median_sensor_height_m() const { return median_sensor_height_m_; }

 private:
  std::size_t nearest_station(const Eigen::Vector3f& p) const;

  std::vector<Eigen::Vector3f> station_;  // stations with a floor
  std::vector<float> floor_z_;            // the floor's height under each
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_cell_;  // (2 m cell key, station), sorted
  std::size_t stations_asked_ = 0;
  double median_sensor_height_m_ = 0.0;
};

}  // namespace armap::stable_map
