// Runs the odometry's mount-calibration solves (odometry/lidar_mount_calibration.hpp) on a thread
// of their own, at normal priority: a solve takes 80-115 ms of CPU every few seconds during the
// first 40 s of a walk, and on the pipeline thread it delayed the poses behind it by as much
// (docs/daemon.md, "Figures"). The odometry decides each solve a fixed number of sweeps after it
// started, so the poses are the same as offline, where the solve runs inline.
#pragma once

#include <thread>

#include "armap/odometry/lidar_mount_calibration.hpp"

namespace armap::daemon {

class MountSolveThread final : public odometry::MountSolveRunner {
 public:
  MountSolveThread() = default;
  MountSolveThread(const MountSolveThread&) = delete;
  MountSolveThread& operator=(const MountSolveThread&) = delete;
  ~MountSolveThread() override { wait(); }

  // One solve at a time (the calibration starts the next only after deciding the last).
  void start(odometry::MountSolveJob& job) override;
  void wait() override;

 private:
  std::thread worker_;
};

}  // namespace armap::daemon
