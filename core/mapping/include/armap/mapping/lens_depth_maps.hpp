// The depth map of every lens image (paper IV-E, the AR Map's "dense depth map per image"): the
// mesh ray-cast through the lens's fisheye model at the lens pose, at the size of the image the
// camera wrote (the rig's intrinsics scaled to it: the simulator's --image-scale, a camera set to a
// smaller still size). Files under depth/ with the lens image's relative name (<capture id>/lens<k>.png),
// as the simulator's ground_truth/depth/, so the two compare file by file.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include "armap/config/rig_config.hpp"
#include "armap/types/kannala_brandt.hpp"

namespace armap::mapping {

// The width and height in a JPEG's frame header (SOF0..SOF15 but DHT/JPG/DAC), from its first
// bytes; nullopt when they hold none (not a JPEG, cut before the frame header, a bad segment).
std::optional<std::pair<int, int>> jpeg_size(std::span<const std::uint8_t> head);
// jpeg_size of a file's first 256 kB; nullopt also when the file cannot be read.
std::optional<std::pair<int, int>> jpeg_file_size(const std::string& path);

// The rig's lens model for an image of width x height: fx, fy, cx, cy scaled by the image's side
// against the rig's (a still at a lower resolution is the same lens, sampled coarser; the
// distortion coefficients act on angles and stay). nullopt when the aspect differs by more than
// 1 % (a crop, not a scale) or a size is not positive.
std::optional<KannalaBrandt> lens_at_size(const config::LensConfig& lens, int width, int height);

}  // namespace armap::mapping
