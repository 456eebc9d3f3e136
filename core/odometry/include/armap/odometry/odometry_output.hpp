// The odometry's output folder, what armap-odom writes and the back end reads
// (docs/file-formats.md has every field, unit and frame):
//   trajectory.tum   T_map_base per sweep, TST seconds with exact microseconds (evo, armap-eval);
//                    named trajectory.tum.partial until the run completes
//   sweeps.jsonl     one line per sweep: stamp, health, flags, feature counts, registration
//                    figures (matches, rms, eigenvalues, degeneracy), velocity, gyro bias
//   scans/NNNNNN.pcd the de-skewed sweep in base at its stamp (binary PCD: x y z intensity ring t,
//                    stamp in the header, t = float seconds from it), when scans are kept
//   map.ply          the de-skewed sweeps in the map frame on a voxel grid (decimated_map.hpp)
//   summary.json     the run's tallies, timing and options, "complete": true (run_summary.hpp)
// Every write is checked: a full disk or an I/O error is an IoError naming the file. Each line and
// scan is complete before the next starts, and the trajectory and sweeps.jsonl are flushed per
// sweep, so a run cut off reads back to its last sweep. Completion is the rename of
// trajectory.tum.partial to trajectory.tum, the last step of finish(): a folder without
// trajectory.tum is a run that did not complete, and armap-eval refuses it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "armap/io/file_handle.hpp"
#include "armap/io/tum.hpp"
#include "armap/odometry/decimated_map.hpp"
#include "armap/odometry/odometry_result.hpp"
#include "armap/odometry/odometry_tally.hpp"
#include "armap/odometry/run_summary.hpp"

namespace armap::odometry {

inline constexpr const char* kTrajectoryFile = "trajectory.tum";
inline constexpr const char* kPartialTrajectoryFile = "trajectory.tum.partial";
inline constexpr const char* kSummaryFile = "summary.json";
inline constexpr const char* kMapFile = "map.ply";

struct OutputOptions {
  bool write_scans = true;
  std::uint32_t scan_every = 1;  // keep every N-th sweep's scan (1 = all)
  bool write_map = true;
  DecimatedMapParams map;
};

class OdometryOutputWriter {
 public:
  // Creates the folder and removes what an earlier run left there (trajectory, summary, map,
  // scans/NNNNNN.pcd), so nothing stale is taken for this run's output.
  OdometryOutputWriter(const std::string& dir, const OutputOptions& options = {});

  void write(const OdometryResult& result);
  // Closes and fsyncs the text files, writes map.ply and summary.json, then renames the trajectory
  // to trajectory.tum. IoError on any failure (the run then stays incomplete).
  void finish(const RunInfo& run);

  const OdometryTally& tally() const { return tally_; }
  // The map's figures so far (none when the map is off).
  std::optional<MapSummary> map_summary() const;
  std::uint64_t sweeps() const { return tally_.sweeps(); }

 private:
  std::string path(const char* name) const { return dir_ + "/" + name; }

  std::string dir_;
  OutputOptions options_;
  io::TumWriter tum_;
  io::FileHandle jsonl_;
  OdometryTally tally_;
  std::optional<DecimatedMap> map_;
};

// One sweeps.jsonl line (no newline), exposed for tests.
std::string sweep_json_line(std::uint64_t index, const OdometryResult& result);

}  // namespace armap::odometry
