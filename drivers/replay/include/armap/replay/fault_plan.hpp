// What the replay's faults (fault_spec.hpp) do, record by record: pure decisions on recorded time
// (seconds from the replay's first record) that ReplaySession carries out on the real sockets,
// the emulator's pty and the CAN end. Deterministic: the same faults, seed and bundle give the
// same bytes, so a failing run can be replayed exactly.
//
// Each fault's timeline is kept (`timeline()`): when it began and ended on the replay's recorded
// clock and on the host's CLOCK_REALTIME (ReplaySession stamps that), and what it did (datagrams
// dropped, frames lost, ...), for the report and for tests that compare it with the pad's state.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "armap/replay/fault_spec.hpp"
#include "armap/replay/lidar_routes.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"

namespace armap::replay {

struct OutgoingDatagram {
  std::size_t route = 0;
  std::vector<std::uint8_t> payload;
};

// A one-off step the session takes on a device when the replay's clock passes it.
enum class DeviceAction : std::uint8_t {
  kImuGarbage,       // write `bytes` random bytes on the line
  kImuBadChecksum,   // the next `count` messages with a wrong checksum
  kImuUnplug,
  kImuReplug,
  kImuMute,
  kImuUnmute,
  kImuReboot,
  kCanGone,          // close the time server's CAN end
  kCanBack,          // open it again
};
const char* to_string(DeviceAction action);

struct DueAction {
  DeviceAction action = DeviceAction::kImuGarbage;
  std::size_t fault = 0;            // index into timeline()
  std::vector<std::uint8_t> bytes;  // kImuGarbage: what to write
  std::uint64_t count = 0;          // kImuBadChecksum
};

// What a trigger gets from the camera under a fault.
struct CameraFaultDecision {
  std::optional<std::size_t> fault;    // index into timeline(); empty: no fault, a normal capture
  std::optional<int> missing_lens;     // kLensFail: that lens's image is not staged
  bool no_images = false;              // kCaptureTimeout: nothing staged, answered anyway
  bool no_answer = false;              // kNoFired
};

struct FaultTimeline {
  Fault fault;
  bool began = false, ended = false;
  double began_recorded_s = 0, ended_recorded_s = 0;
  std::int64_t began_host_ns = 0, ended_host_ns = 0;  // CLOCK_REALTIME, set by the session
  std::uint64_t items = 0;  // what it did: datagrams dropped / duplicated / damaged / sent, frames lost, bytes written
  std::string effect;       // a sentence: "dropped 180 datagrams in 18 bursts"
};

class FaultPlan {
 public:
  // Checks every lidar fault's `lidar` against the routes (throws FaultSpecError naming the ids
  // there are). `seed` drives the random bytes (corruption, line noise).
  FaultPlan(std::vector<Fault> faults, const LidarRoutes& routes, std::uint32_t seed = 1);

  bool empty() const { return timeline_.empty(); }

  // The datagram of `route` the bundle has at recorded time `t_s`: what to send instead (none,
  // itself, a damaged copy, two copies, or a held one after it), appended to `out`.
  void on_lidar_datagram(double t_s, std::size_t route, std::span<const std::uint8_t> payload,
                         std::vector<OutgoingDatagram>& out);
  // Foreign datagrams due by `t_s`: each to a lidar route's destination from `foreign_source()`.
  void foreign_due(double t_s, std::vector<OutgoingDatagram>& out);
  // The one foreign sender address of the plan (its first lidar_foreign fault's), if any.
  std::optional<std::string> foreign_source() const;

  // A ts->host frame of this kind at `t_s`: true when it is lost.
  bool drop_time_server_frame(double t_s, timeserver::TsFrameKind kind);
  // Steps whose time has come by `t_s`, in time order, each once.
  std::vector<DueAction> actions_due(double t_s);
  // The trigger the daemon sends at `t_s`: which camera fault (if any) it meets; each camera fault
  // takes the first trigger at or after its time.
  CameraFaultDecision on_trigger(double t_s);

  // Before the end of the replay: faults still running are ended at `t_s` (their device steps
  // back, e.g. the IMU replugged), returned as actions.
  std::vector<DueAction> finish(double t_s);

  const std::vector<FaultTimeline>& timeline() const { return timeline_; }
  // The session stamps host times on the edges it carried out.
  void stamp_began(std::size_t fault, std::int64_t host_ns);
  void stamp_ended(std::size_t fault, std::int64_t host_ns);
  // Every fault whose window passed `t_s` without an event marks began/ended (window kinds).
  void advance(double t_s);

 private:
  struct RouteState {
    std::optional<OutgoingDatagram> held;  // reorder: waiting for its successor
    std::vector<std::uint64_t> seen;       // per fault: datagrams of this route it has seen
  };
  bool hits_route(const Fault& f, std::size_t route) const;
  std::vector<std::uint8_t> damaged(const Fault& f, std::span<const std::uint8_t> payload);
  std::vector<std::uint8_t> clock_shifted(const Fault& f, bool difop, std::span<const std::uint8_t> payload) const;
  void mark_began(std::size_t i, double t_s);
  void mark_ended(std::size_t i, double t_s);

  std::vector<FaultTimeline> timeline_;
  std::vector<LidarSocketRoute> routes_;
  std::vector<RouteState> route_state_;
  std::vector<bool> edges_done_begin_, edges_done_end_;
  std::vector<double> next_foreign_s_;
  std::vector<std::uint64_t> frames_left_;  // pps_loss / pulse_loss: frames still to lose
  std::vector<bool> camera_used_;
  std::mt19937 rng_;
};

}  // namespace armap::replay
