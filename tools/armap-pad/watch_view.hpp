// What `armap-pad watch` shows: on a terminal a screen redrawn in place (state, sensor health,
// guidance highlighted, latest pose, coverage sketch); into a pipe or log one line per state.
// Pure text from what the pad has received, so it is tested without DDS or a terminal.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "armap.h"
#include "armap/daemon/dds/sample.hpp"
#include "coverage_sketch.hpp"

namespace armap::tools::pad {

// What the pad has received so far.
struct WatchModel {
  std::optional<daemon::dds::Sample<armap_msg_DaemonState>> state;
  double state_age_s = 0.0;                 // since the latest state arrived
  std::optional<armap_msg_PoseSample> pose;  // no heap members: a plain copy
  CoverageSketch sketch;
  std::uint64_t poses = 0, previews = 0;
  std::uint64_t previews_missed = 0;        // gaps in the previews' seq (best effort)
  std::uint64_t last_preview_seq = 0;
  std::uint32_t daemons = 0;                // matched state writers
};

struct ScreenStyle {
  bool colour = true;   // ANSI bold red for guidance
  int sketch_cols = 60;
  int sketch_rows = 24;
};

// The whole screen, without the escape codes that clear the terminal.
std::string render_screen(const WatchModel& model, const std::string& rig_label, std::uint32_t domain,
                          const ScreenStyle& style);

// One line for a log: seq, session, bytes, each lidar's rate and sync, IMU, guidance flags.
std::string state_line(const armap_msg_DaemonState& state);

// 1536 -> "1.5 KiB"; bytes as an operator reads them.
std::string human_bytes(std::uint64_t bytes);

}  // namespace armap::tools::pad
