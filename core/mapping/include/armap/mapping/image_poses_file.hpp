// image_poses.json: the lens poses of every capture (lens_poses.hpp) as armap-map writes them and
// armap-eval reads them back (docs/file-formats.md "image_poses.json"):
//   {"format": "armap-image-poses", "version": 1, "frame": ..., "images": [{"capture_id", "lens",
//    "lens_id", "stamp_s", "file", "T_map_cam": {"t": [x, y, z], "q": [x, y, z, w]}}...],
//    "skipped": ["..."]}
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/mapping/lens_poses.hpp"

namespace armap::mapping {

nlohmann::json image_poses_document(const LensPoses& poses);

// std::runtime_error "SOURCE: images[N]: ..." for another format or version, a missing member, a
// wrong type, a non-finite number or a quaternion that is not unit.
std::vector<LensPose> parse_image_poses(const nlohmann::json& document, const std::string& source);

}  // namespace armap::mapping
