#include "armap/daemon/mount_solve_thread.hpp"

#include "armap/daemon/thread_setup.hpp"

namespace armap::daemon {

void MountSolveThread::start(odometry::MountSolveJob& job) {
  wait();
  worker_ = std::thread([&job] {
    // Started from the pipeline thread, it would inherit SCHED_FIFO: a solve must never preempt the
    // stages that keep up with the sensors. (Refusal to lower a priority cannot happen; the report
    // is not logged from here.)
    apply_thread_settings("mount_solve", ThreadSettings{});
    odometry::solve(job);
  });
}

void MountSolveThread::wait() {
  if (worker_.joinable()) worker_.join();
}

}  // namespace armap::daemon
