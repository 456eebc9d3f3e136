// What the armap-replay tool tests share: the tool and fake_armapd as built, rigs with other
// addresses, a bundle with lens images. The tests run inside a network namespace with the default
// rig's addresses on lo (tests/drivers/replay/run_in_netns.sh).
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/captures_log.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/sim_bundle.hpp"
#include "../tool_test.hpp"

namespace armap::test {

class ReplaySuite : public BundleSuite<5, 3> {
 protected:
  static SplitResult replay(const std::vector<std::string>& args) { return tool(ARMAP_REPLAY_EXE, args); }
  // --with-daemon into fake_armapd, recording into a fresh folder `record`.
  static SplitResult with_fake_daemon(const std::string& bundle, const std::string& record,
                                      std::vector<std::string> more) {
    std::vector<std::string> args = {bundle, "--with-daemon", "--record", record, "--daemon", FAKE_ARMAPD_EXE, "--quiet"};
    args.insert(args.end(), more.begin(), more.end());
    return replay(args);
  }
  static bundle::Manifest manifest_of(const std::string& dir) {
    return bundle::read_manifest(dir + "/" + bundle::kManifest);
  }
};

// The bundle's rig with its lidars and host moved to 10.77.0.x (addresses no test namespace has).
inline std::string rig_elsewhere(const std::string& bundle, const std::string& path) {
  config::RigConfig rig = config::parse_rig_config(bundle::read_manifest(bundle + "/manifest.json").rig_yaml, "manifest");
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
    rig.lidars[i].lidar_ip = "10.77.0." + std::to_string(i + 1);
    rig.lidars[i].host_ip = "10.77.0.10";
  }
  write_text(path, config::emit_rig_yaml(rig));
  return path;
}

// A copy of the bundle whose captures have four lens images each ("JPEG" bytes naming them).
inline std::string bundle_with_images(const std::string& bundle, const std::string& copy) {
  copy_bundle(bundle, copy);
  const std::string log_path = copy + "/" + bundle::kCapturesJsonl;
  bundle::CapturesLog log = bundle::read_captures_log(log_path);
  std::string text;
  for (CaptureEvent& c : log.captures) {
    c.status = CaptureStatus::kOk;
    c.files.clear();
    for (int k = 0; k < 4; ++k) {
      const std::string rel = "camera/" + std::to_string(c.capture_id) + "/lens" + std::to_string(k) + ".jpg";
      write_text(copy + "/" + rel, "\xFF\xD8\xFF\xE0 recorded capture " + std::to_string(c.capture_id) + " lens " +
                                       std::to_string(k));
      c.files.push_back(rel);
    }
    text += bundle::format_capture_line(c);
  }
  write_text(log_path, text);
  return copy;
}

inline bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

}  // namespace armap::test
