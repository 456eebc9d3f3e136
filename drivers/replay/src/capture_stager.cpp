#include "armap/replay/capture_stager.hpp"

#include <algorithm>
#include <filesystem>
#include <utility>

#include "armap/bundle/captures_log.hpp"
#include "armap/bundle/bundle_layout.hpp"

namespace armap::replay {

namespace fs = std::filesystem;

namespace {
constexpr int kLenses = 4;  // rig.md: cam0..cam3
}

int lens_of_image_path(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  if (stem.size() != 5 || stem.rfind("lens", 0) != 0) return -1;
  const int k = stem[4] - '0';
  return k >= 0 && k < kLenses ? k : -1;
}

CaptureStager::CaptureStager(std::string bundle_dir, std::vector<CaptureEvent> captures, std::string staging_dir)
    : bundle_dir_(std::move(bundle_dir)), captures_(std::move(captures)), staging_dir_(std::move(staging_dir)) {}

StagedCapture CaptureStager::stage(std::uint32_t capture_id, const std::vector<int>& withheld) {
  StagedCapture out;
  out.capture_id = capture_id;
  if (captures_.empty()) return out;
  const CaptureEvent& recorded = captures_[next_];
  next_ = (next_ + 1) % captures_.size();
  out.recorded_id = recorded.capture_id;
  if (!can_stage() || !bundle::has_usable_images(recorded)) return out;
  const fs::path target_dir = fs::path(staging_dir_) / bundle::kCameraDir / std::to_string(capture_id);
  fs::create_directories(target_dir);
  for (const std::string& file : recorded.files) {
    const fs::path from = fs::path(bundle_dir_) / file;
    std::error_code ec;
    if (lens_of_image_path(file) < 0 || !fs::is_regular_file(from, ec)) {
      out.missing.push_back(file);
      continue;
    }
    if (std::find(withheld.begin(), withheld.end(), lens_of_image_path(file)) != withheld.end()) {
      ++out.withheld;
      continue;
    }
    const fs::path to = target_dir / fs::path(file).filename();
    const fs::path partial = target_dir / ("." + fs::path(file).filename().string() + ".partial");
    fs::copy_file(from, partial, fs::copy_options::overwrite_existing);
    fs::rename(partial, to);
    ++out.images;
  }
  images_staged_ += out.images;
  return out;
}

}  // namespace armap::replay
