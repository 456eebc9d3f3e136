// armap.json: the index of an AR Map folder (paper IV-E: colour images with 6-DoF poses, a dense
// depth map per image, the point-cloud map), so that a person or a loader finds every file, the
// frames and units, the rig used and what wrote it without reading our docs. Format
// "armap-ar-map" version 1 (docs/file-formats.md).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/mapping/lens_poses.hpp"

namespace armap::mapping {

struct ArMapFile {
  std::string path;  // relative to the AR Map folder; a folder ends in '/'
  std::string what;  // one line
};

struct ArMapImage {
  const LensPose* pose = nullptr;  // its capture, lens, shutter and T_map_cam
  std::string image;               // images/<capture>/lens<k>.jpg, empty when none
  std::string depth;               // depth/<capture>/lens<k>.png, empty when none
};

struct ArMapIndex {
  std::string version;  // the software's version line
  std::string bundle;   // the capture bundle it was made from
  std::string rig;      // the rig file written beside (rig.yaml)
  std::vector<ArMapFile> files;
  std::vector<ArMapImage> images;
};

nlohmann::json ar_map_document(const ArMapIndex& index);

}  // namespace armap::mapping
