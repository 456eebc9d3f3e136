// Calibrates the mounting of the other lidar against the lead (horizontal) one during the first
// seconds of a walk, standing or walking.
//
// The rig file holds the lidars' nominal mounting; a real backpack is off by about a centimetre and a
// few tenths of a degree. Two lidars that disagree by that much make the registration settle on a
// compromise that shifts with the scene, and the walk drifts (docs/odometry.md, "Mounts"). While
// calibrating, only the lead lidar registers and builds the map; every few sweeps the other lidar's
// features are kept with the base pose the lead lidar gave them, and from time to time all kept
// sweeps are registered against the lead lidar's map for one mount correction
// (registration/mount_registration.hpp). Walking gives the sweeps different viewpoints, so the
// correction does not need a stand. It is accepted once the two halves of the kept sweeps (odd and
// even) give the same correction within the agreement bounds, in every direction the sweeps observe;
// directions that stay unobserved keep the nominal mount and are reported.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "armap/types/pose.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/mount_registration.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace armap::odometry {

struct MountCalibrationParams {
  bool enabled = true;
  double attempt_every_s = 5.0;  // a solve on the kept sweeps this often
  double give_up_s = 40.0;       // not agreed by then: keep the nominal mount (refused)
  int keep_every_sweeps = 3;     // one sweep in this many is kept
  int keep_every_planar = 4;     // and one planar feature in this many of it (edges: all)
  int min_kept_sweeps = 20;
  // A walk that has not turned this much sees the mount's forward offset only through what faces
  // it: wait for the turn (README: "Mount calibration") until give_up_s.
  double min_heading_span_rad = 1.0;
  // The odd and even halves must agree this well (README: "Mount calibration").
  double agree_translation_m = 0.004;
  double agree_rotation_rad = 0.0009;  // 0.05 deg
  // Beyond these it is not a mounting tolerance but a wrong rig file or a failed estimate: refused.
  double max_translation_m = 0.05;
  double max_rotation_rad = 0.035;  // 2 deg
  int max_iterations = 30;
  // An attempt is decided this many sweeps after it starts, wherever it ran (inline, or on a
  // MountSolveRunner's thread): the same sweep sees the same decision, so the poses do not depend
  // on how fast the solve was. 0: decided on the sweep it started (inline only).
  int decide_after_sweeps = 5;
  // Features match only map surfaces this close: a mounting error moves a point by centimetres, and
  // a feature whose surface the lead lidar has not mapped must not borrow a neighbouring one.
  float max_correspondence_m = 0.3f;
};

enum class MountCalibrationState : std::uint8_t { kCollecting, kCalibrated, kRefused, kSkipped };
const char* to_string(MountCalibrationState state);

struct MountCalibrationResult {
  MountCalibrationState state = MountCalibrationState::kCollecting;
  Pose3d correction;       // new T_base_lidar = correction * nominal T_base_lidar (base frame)
  Pose3d disagreement;     // between the two halves' corrections (the last attempt)
  int unobserved_directions = 0;  // held at the nominal mount
  double weakest_eigenvalue = 0;  // of the last solve's normalised normal matrix (degeneracy.hpp)
  int kept_sweeps = 0;
  double elapsed_s = 0;    // lidar time from the first sweep to the decision
  int attempts = 0;
  double planar_rms_m = 0;
};

// One attempt's solve, self-contained: its own copy of the lead lidar's map and of the kept
// sweeps, so it can run on another thread while the odometry goes on changing both.
struct MountSolveJob {
  registration::FeatureMap lead_map;
  std::vector<registration::MountObservation> kept;
  registration::RegistrationParams params;
  int max_iterations = 0;
  bool last = false;  // the deadline's attempt: decides either way
  // Filled by solve(): all kept sweeps, and the odd and even halves from the full solution.
  registration::MountRegistrationResult full, odd, even;
};
void solve(MountSolveJob& job);

// Where attempts run. start() may return before the job is solved; wait() returns once it is.
// Without a runner the calibration solves inline, on the odometry's thread.
class MountSolveRunner {
 public:
  virtual ~MountSolveRunner() = default;
  virtual void start(MountSolveJob& job) = 0;
  virtual void wait() = 0;
};

class LidarMountCalibration {
 public:
  explicit LidarMountCalibration(const MountCalibrationParams& params = {});
  ~LidarMountCalibration();
  LidarMountCalibration(const LidarMountCalibration&) = delete;
  LidarMountCalibration& operator=(const LidarMountCalibration&) = delete;
  LidarMountCalibration(LidarMountCalibration&&) = delete;
  LidarMountCalibration& operator=(LidarMountCalibration&&) = delete;

  // nullptr: inline. The runner must outlive the calibration (or its last attempt).
  void set_runner(MountSolveRunner* runner) { runner_ = runner; }

  bool collecting() const { return result_.state == MountCalibrationState::kCollecting; }
  // One sweep while collecting: its stamp (s since the first sweep), whether the lead lidar tracked
  // it, the base pose, the lead lidar's map, and the other lidar's features in base through its
  // nominal mount. Returns true when the calibration is decided with this sweep.
  bool add_sweep(double elapsed_s, bool tracked, const Pose3d& T_map_base, const registration::FeatureMap& lead_map,
                 const std::vector<Eigen::Vector3f>& other_edges_base,
                 const std::vector<Eigen::Vector3f>& other_planars_base,
                 const registration::RegistrationParams& registration_params);
  // The walk ended before a decision: decide on what was kept, as at the deadline.
  void end_of_input(const registration::FeatureMap& lead_map, const registration::RegistrationParams& params);
  const MountCalibrationResult& result() const { return result_; }

 private:
  // Starts a solve on the kept sweeps (on the runner, if any).
  void start_attempt(const registration::FeatureMap& lead_map, const registration::RegistrationParams& params,
                     bool last);
  // Waits for the started solve and decides if it can (or must: `last`); true when decided.
  bool decide_attempt();
  void finish(MountCalibrationState state);

  MountCalibrationParams params_;
  std::vector<registration::MountObservation> kept_;
  int sweeps_seen_ = 0;
  double next_attempt_s_ = 0;
  MountCalibrationResult result_;
  MountSolveRunner* runner_ = nullptr;
  std::unique_ptr<MountSolveJob> job_;  // the attempt started and not yet decided
  int sweeps_since_start_ = 0;
};

}  // namespace armap::odometry
