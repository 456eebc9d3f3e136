// The camera half of the time server's role in a replay: before the replayer answers a
// HOST_CAM_TRIGGER, it puts the lens images of the bundle's next recorded capture where the
// daemon's directory camera backend will look for them (rig camera.directory:
// <dir>/camera/<full capture id>/lens<k>.<ext>), so the daemon fetches what the real camera
// delivered for that shot.
//
// Captures are taken in captures.jsonl order; when the daemon asks for more than the bundle holds,
// the sequence starts over (cycling keeps every later capture real images rather than repeating
// one). A capture without usable images (no_images, timeout; capture-bundle.md) stages nothing and
// the daemon reports its lenses as failed, as it would on the rig. Each file is copied under a
// temporary name and renamed, so the daemon never reads half an image.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "armap/types/capture_event.hpp"

namespace armap::replay {

struct StagedCapture {
  std::uint32_t capture_id = 0;                 // the daemon's (full) id the images are staged under
  std::optional<std::uint32_t> recorded_id;     // the bundle's capture they come from (none: the bundle has none)
  std::uint32_t images = 0;                     // files staged
  std::vector<std::string> missing;             // files captures.jsonl lists that the bundle lacks
  std::uint32_t withheld = 0;                   // images not staged on purpose (a camera fault)
};

class CaptureStager {
 public:
  // staging_dir empty: nothing can be staged (a rig whose camera backend is v4l2); captures are
  // still counted through.
  CaptureStager(std::string bundle_dir, std::vector<CaptureEvent> captures, std::string staging_dir);

  // Throws std::filesystem::filesystem_error when a file cannot be written. The lenses in
  // `withheld` get no image (a failed lens, a capture that never delivers): the capture is used up
  // all the same, as the camera's shot is.
  StagedCapture stage(std::uint32_t capture_id, const std::vector<int>& withheld = {});

  bool can_stage() const { return !staging_dir_.empty(); }
  std::uint64_t images_staged() const { return images_staged_; }

 private:
  std::string bundle_dir_;
  std::vector<CaptureEvent> captures_;
  std::string staging_dir_;
  std::size_t next_ = 0;
  std::uint64_t images_staged_ = 0;
};

// The lens index of a bundle image path ("camera/3/lens2.jpg" -> 2), or -1 when the name is not
// lens<k>.<ext> with k a lens of the camera.
int lens_of_image_path(const std::string& path);

}  // namespace armap::replay
