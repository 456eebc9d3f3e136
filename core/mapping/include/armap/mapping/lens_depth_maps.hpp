// The depth map of every lens image (paper IV-E, the AR Map's "dense depth map per image"): the
// mesh ray-cast through the lens's fisheye model at the lens pose, at the size of the image the
// camera wrote (the rig's intrinsics scaled to it: the simulator's --image-scale, a camera set to a
// smaller still size; the size from io::read_jpeg_size). Files under depth/ with the lens image's
// relative name (<capture id>/lens<k>.png), as the simulator's ground_truth/depth/, so the two
// compare file by file.
#pragma once

#include <optional>

#include "armap/config/rig_config.hpp"
#include "armap/types/kannala_brandt.hpp"

namespace armap::mapping {

// The rig's lens model for an image of width x height: fx, fy, cx, cy scaled by the image's side
// against the rig's (a still at a lower resolution is the same lens, sampled coarser; the
// distortion coefficients act on angles and stay). nullopt when the aspect differs by more than
// 1 % (a crop, not a scale) or a size is not positive.
std::optional<KannalaBrandt> lens_at_size(const config::LensConfig& lens, int width, int height);

}  // namespace armap::mapping
