#include "armap/replay/fault_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "armap/robosense/rs16_protocol.hpp"
#include "armap/robosense/rs_timestamp.hpp"

namespace armap::replay {

namespace {

// A free-running RS-16 counts from its power-up in 2017 (sensors.md §1.6: "header year 2017").
constexpr TstUs kFreeRunningEpochUs = 1'483'228'800'000'000;  // 2017-01-01T00:00:00Z

bool is_lidar(FaultKind k) { return std::string_view(device_of(k)) == "lidar"; }
bool is_camera(FaultKind k) { return std::string_view(device_of(k)) == "camera"; }

// The step that ends a lasting device fault (the IMU plugged back in, unmuted; the bus back), or
// none for faults that end by themselves. One table for the fault's end and for the replay's end.
std::optional<DeviceAction> undo_of(FaultKind k) {
  switch (k) {
    case FaultKind::kImuUnplug:
      return DeviceAction::kImuReplug;
    case FaultKind::kImuMute:
      return DeviceAction::kImuUnmute;
    case FaultKind::kCanGone:
      return DeviceAction::kCanBack;
    default:
      return std::nullopt;
  }
}

// "1 datagram dropped", "12 datagrams dropped": `what` is written for many; its first word loses
// its plural s for one.
std::string count_sentence(std::uint64_t n, const std::string& what) {
  std::string text = what;
  const std::size_t space = text.find(' ');
  const std::size_t end = space == std::string::npos ? text.size() : space;
  if (n == 1 && end > 0 && text[end - 1] == 's') text.erase(end - 1, 1);
  return std::to_string(n) + " " + text;
}

}  // namespace

const char* to_string(DeviceAction a) {
  switch (a) {
    case DeviceAction::kImuGarbage:
      return "imu garbage";
    case DeviceAction::kImuBadChecksum:
      return "imu bad checksum";
    case DeviceAction::kImuUnplug:
      return "imu unplug";
    case DeviceAction::kImuReplug:
      return "imu replug";
    case DeviceAction::kImuMute:
      return "imu mute";
    case DeviceAction::kImuUnmute:
      return "imu unmute";
    case DeviceAction::kImuReboot:
      return "imu reboot";
    case DeviceAction::kCanGone:
      return "can gone";
    case DeviceAction::kCanBack:
      return "can back";
  }
  return "?";
}

FaultPlan::FaultPlan(std::vector<Fault> faults, const LidarRoutes& routes, std::uint32_t seed)
    : routes_(routes.sockets()), route_state_(routes.sockets().size()), rng_(seed) {
  sort_faults(faults);
  for (Fault& f : faults) {
    if (!f.lidar.empty() && is_lidar(f.kind)) {
      const bool known = std::any_of(routes_.begin(), routes_.end(), [&](const LidarSocketRoute& r) { return r.lidar_id == f.lidar; });
      if (!known) {
        std::string ids;
        for (const LidarSocketRoute& r : routes_) {
          if (ids.find(r.lidar_id) == std::string::npos) ids += (ids.empty() ? "" : ", ") + r.lidar_id;
        }
        throw FaultSpecError("fault `" + f.text + "`: the daemon's rig has no lidar `" + f.lidar + "` (it has " + ids + ")");
      }
    }
    FaultTimeline t;
    t.fault = std::move(f);
    timeline_.push_back(std::move(t));
  }
  const std::size_t n = timeline_.size();
  edges_done_begin_.assign(n, false);
  edges_done_end_.assign(n, false);
  next_foreign_s_.assign(n, 0);
  frames_left_.assign(n, 0);
  camera_used_.assign(n, false);
  for (RouteState& r : route_state_) r.seen.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Fault& f = timeline_[i].fault;
    next_foreign_s_[i] = f.at_s;
    if (f.kind == FaultKind::kPpsLoss || f.kind == FaultKind::kPulseLoss) {
      frames_left_[i] = static_cast<std::uint64_t>(f.number("count"));
    }
  }
}

void FaultPlan::mark_began(std::size_t i, double t_s) {
  FaultTimeline& t = timeline_[i];
  if (t.began) return;
  t.began = true;
  t.began_recorded_s = t_s;
}

void FaultPlan::mark_ended(std::size_t i, double t_s) {
  FaultTimeline& t = timeline_[i];
  if (t.ended) return;
  mark_began(i, t_s);
  t.ended = true;
  t.ended_recorded_s = t_s;
}

void FaultPlan::stamp_began(std::size_t i, std::int64_t host_ns) {
  if (timeline_[i].began_host_ns == 0) timeline_[i].began_host_ns = host_ns;
}
void FaultPlan::stamp_ended(std::size_t i, std::int64_t host_ns) {
  if (timeline_[i].ended_host_ns == 0) timeline_[i].ended_host_ns = host_ns;
}

void FaultPlan::advance(double t_s) {
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    const Fault& f = timeline_[i].fault;
    if (!has_duration(f.kind) || is_camera(f.kind)) continue;
    if (t_s >= f.at_s) mark_began(i, f.at_s);
    if (t_s >= f.end_s()) mark_ended(i, f.end_s());
  }
}

bool FaultPlan::hits_route(const Fault& f, std::size_t route) const {
  return is_lidar(f.kind) && (f.lidar.empty() || routes_[route].lidar_id == f.lidar);
}

std::vector<std::uint8_t> FaultPlan::damaged(const Fault& f, std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out(payload.begin(), payload.end());
  if (out.empty()) return out;
  if (f.how == "magic") {
    out[0] = static_cast<std::uint8_t>(out[0] ^ 0xFF);  // 0x55 -> 0xAA: no RS-16 header
  } else if (f.how == "tail") {
    // The two bytes the decoder checks last (MSOP tail 00 FF at 1246; DIFOP's 0F F0): a packet
    // cut or overwritten at its end.
    out[out.size() - 2] = static_cast<std::uint8_t>(out[out.size() - 2] ^ 0x5A);
    out[out.size() - 1] = static_cast<std::uint8_t>(out[out.size() - 1] ^ 0xA5);
  } else {
    std::uniform_int_distribution<int> byte(0, 255);
    for (std::uint8_t& b : out) b = static_cast<std::uint8_t>(byte(rng_));
  }
  return out;
}

std::vector<std::uint8_t> FaultPlan::clock_shifted(const Fault& f, bool difop, std::span<const std::uint8_t> payload) const {
  std::vector<std::uint8_t> out(payload.begin(), payload.end());
  const std::size_t at = difop ? robosense::kDifopTimeOffset : robosense::kMsopTimeOffset;
  if (out.size() < at + 10) return out;
  robosense::RsTimestamp ts;
  if (!robosense::parse_rs_timestamp(out.data() + at, ts)) return out;  // already no clock: left as it is
  TstUs shifted = ts.tst_us;
  if (f.kind == FaultKind::kLidarClockStep) {
    shifted += static_cast<TstUs>(std::llround(f.number("step") * 1e6));
  } else {
    // Free-running from 2017 since its power-up, which the fault places at the recorded time
    // since the fault began (any monotonic count would do; this one is easy to read).
    shifted = kFreeRunningEpochUs + (ts.tst_us % 86'400'000'000LL);
    if (difop && out.size() > robosense::kDifopGpsStatusOffset) out[robosense::kDifopGpsStatusOffset] = 0x00;
  }
  const std::array<std::uint8_t, 10> enc = robosense::encode_rs_timestamp(shifted);
  std::copy(enc.begin(), enc.end(), out.begin() + static_cast<std::ptrdiff_t>(at));
  return out;
}

void FaultPlan::on_lidar_datagram(double t_s, std::size_t route, std::span<const std::uint8_t> payload,
                                  std::vector<OutgoingDatagram>& out) {
  advance(t_s);
  RouteState& rs = route_state_[route];
  const bool difop = routes_[route].difop;
  std::vector<std::uint8_t> bytes(payload.begin(), payload.end());
  bool drop = false;
  int copies = 1;
  std::optional<std::size_t> reorder;
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    const Fault& f = timeline_[i].fault;
    if (!hits_route(f, route) || !f.active_at(t_s)) continue;
    FaultTimeline& t = timeline_[i];
    const std::uint64_t k = rs.seen[i]++;
    switch (f.kind) {
      case FaultKind::kLidarLoss: {
        const auto burst = static_cast<std::uint64_t>(f.number("burst"));
        const auto period = burst + static_cast<std::uint64_t>(f.number("gap"));
        if (k % period < burst) {
          drop = true;
          ++t.items;
        }
        break;
      }
      case FaultKind::kLidarSilent:
        drop = true;
        ++t.items;
        break;
      case FaultKind::kLidarDuplicate:
        if ((k + 1) % static_cast<std::uint64_t>(f.number("every")) == 0) {
          copies = 2;
          ++t.items;
        }
        break;
      case FaultKind::kLidarCorrupt:
        if ((k + 1) % static_cast<std::uint64_t>(f.number("every")) == 0) {
          bytes = damaged(f, bytes);
          ++t.items;
        }
        break;
      case FaultKind::kLidarClockStep:
      case FaultKind::kLidarUnsynced:
        bytes = clock_shifted(f, difop, bytes);
        ++t.items;
        break;
      case FaultKind::kLidarReorder:
        if (!difop) reorder = i;  // DIFOP is once a second: nothing to swap it with
        break;
      case FaultKind::kLidarForeign:
        break;  // foreign_due sends those
      default:
        break;
    }
  }
  if (drop) {
    // A held datagram waits for a successor that the loss took: it goes now, in order.
    if (rs.held) {
      out.push_back(std::move(*rs.held));
      rs.held.reset();
    }
    return;
  }
  OutgoingDatagram d{route, std::move(bytes)};
  if (reorder) {
    if (!rs.held) {
      rs.held = std::move(d);
      return;
    }
    ++timeline_[*reorder].items;
    out.push_back(std::move(d));
    out.push_back(std::move(*rs.held));
    rs.held.reset();
    return;
  }
  if (rs.held) {  // the reorder window ended with one held
    out.push_back(std::move(*rs.held));
    rs.held.reset();
  }
  for (int c = 1; c < copies; ++c) out.push_back(d);
  out.push_back(std::move(d));
}

std::optional<std::string> FaultPlan::foreign_source() const {
  for (const FaultTimeline& t : timeline_) {
    if (t.fault.kind == FaultKind::kLidarForeign) return t.fault.from;
  }
  return std::nullopt;
}

void FaultPlan::foreign_due(double t_s, std::vector<OutgoingDatagram>& out) {
  advance(t_s);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    const Fault& f = timeline_[i].fault;
    if (f.kind != FaultKind::kLidarForeign) continue;
    const double period = 1.0 / f.number("rate");
    while (next_foreign_s_[i] <= t_s && next_foreign_s_[i] < f.end_s()) {
      // Round-robin over the lidar routes it hits: a chatty device on the lidar network, sending
      // what looks like an RS-16 header followed by noise (the daemon must tell it by address).
      std::vector<std::size_t> targets;
      for (std::size_t r = 0; r < routes_.size(); ++r) {
        if (hits_route(f, r)) targets.push_back(r);
      }
      const std::size_t r = targets[timeline_[i].items % targets.size()];
      std::vector<std::uint8_t> p(routes_[r].difop ? 1248 : 1248);
      for (std::uint8_t& b : p) b = static_cast<std::uint8_t>(byte(rng_));
      std::copy(robosense::kMsopMagic.begin(), robosense::kMsopMagic.end(), p.begin());
      out.push_back({r, std::move(p)});
      ++timeline_[i].items;
      next_foreign_s_[i] += period;
    }
  }
}

bool FaultPlan::drop_time_server_frame(double t_s, timeserver::TsFrameKind kind) {
  advance(t_s);
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    FaultTimeline& t = timeline_[i];
    const Fault& f = t.fault;
    if (t_s < f.at_s) continue;
    const bool pps = kind == timeserver::TsFrameKind::kPps;
    const bool pulse = kind == timeserver::TsFrameKind::kImuPulse;
    if ((f.kind == FaultKind::kPpsLoss && pps) || (f.kind == FaultKind::kPulseLoss && pulse)) {
      if (frames_left_[i] == 0) continue;
      mark_began(i, t_s);
      --frames_left_[i];
      ++t.items;
      if (frames_left_[i] == 0) mark_ended(i, t_s);
      return true;
    }
    if (f.kind == FaultKind::kPpsStop && pps && f.active_at(t_s)) {
      ++t.items;
      return true;
    }
    if (f.kind == FaultKind::kCanGone && f.active_at(t_s)) {
      ++t.items;  // the bus is gone: nothing reaches the host
      return true;
    }
  }
  return false;
}

std::vector<DueAction> FaultPlan::actions_due(double t_s) {
  advance(t_s);
  std::vector<DueAction> out;
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    FaultTimeline& t = timeline_[i];
    const Fault& f = t.fault;
    DueAction a;
    a.fault = i;
    if (!edges_done_begin_[i] && t_s >= f.at_s) {
      bool acts = true;
      switch (f.kind) {
        case FaultKind::kImuGarbage:
          a.action = DeviceAction::kImuGarbage;
          a.bytes.resize(static_cast<std::size_t>(f.number("bytes")));
          // Line noise, with no 0xFA: a stray preamble would make the framer wait for a message
          // that never comes, which is a different fault (a cut message).
          for (std::uint8_t& b : a.bytes) {
            do {
              b = static_cast<std::uint8_t>(byte(rng_));
            } while (b == 0xFA);
          }
          t.items = a.bytes.size();
          break;
        case FaultKind::kImuBadChecksum:
          a.action = DeviceAction::kImuBadChecksum;
          a.count = static_cast<std::uint64_t>(f.number("count"));
          t.items = a.count;
          break;
        case FaultKind::kImuUnplug:
          a.action = DeviceAction::kImuUnplug;
          break;
        case FaultKind::kImuMute:
          a.action = DeviceAction::kImuMute;
          break;
        case FaultKind::kImuReboot:
          a.action = DeviceAction::kImuReboot;
          break;
        case FaultKind::kCanGone:
          a.action = DeviceAction::kCanGone;
          break;
        default:
          acts = false;
      }
      if (acts) {
        edges_done_begin_[i] = true;
        mark_began(i, f.at_s);
        if (!has_duration(f.kind)) mark_ended(i, f.at_s);
        out.push_back(a);
      }
    }
    if (edges_done_begin_[i] && !edges_done_end_[i] && t_s >= f.end_s()) {
      if (const std::optional<DeviceAction> undo = undo_of(f.kind)) {
        a.action = *undo;
        edges_done_end_[i] = true;
        mark_ended(i, f.end_s());
        out.push_back(a);
      }
    }
  }
  return out;
}

std::vector<DueAction> FaultPlan::finish(double t_s) {
  // Device faults still on are undone at the end, so the daemon is stopped on a whole rig.
  std::vector<DueAction> out;
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    FaultTimeline& t = timeline_[i];
    if (!edges_done_begin_[i] || edges_done_end_[i]) continue;
    const std::optional<DeviceAction> undo = undo_of(t.fault.kind);
    if (!undo) continue;
    DueAction a;
    a.fault = i;
    a.action = *undo;
    edges_done_end_[i] = true;
    mark_ended(i, t_s);
    out.push_back(a);
  }
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    if (timeline_[i].began && has_duration(timeline_[i].fault.kind)) mark_ended(i, std::min(t_s, timeline_[i].fault.end_s()));
    FaultTimeline& t = timeline_[i];
    switch (t.fault.kind) {
      case FaultKind::kLidarLoss:
      case FaultKind::kLidarSilent:
        t.effect = count_sentence(t.items, "datagrams dropped");
        break;
      case FaultKind::kLidarReorder:
        t.effect = count_sentence(t.items, "pairs swapped");
        break;
      case FaultKind::kLidarDuplicate:
        t.effect = count_sentence(t.items, "datagrams sent twice");
        break;
      case FaultKind::kLidarCorrupt:
        t.effect = count_sentence(t.items, "datagrams damaged") + " (" + t.fault.how + ")";
        break;
      case FaultKind::kLidarForeign:
        t.effect = count_sentence(t.items, "datagrams sent from ") + t.fault.from + " (a foreign sender)";
        break;
      case FaultKind::kLidarClockStep:
      case FaultKind::kLidarUnsynced:
        t.effect = count_sentence(t.items, "datagrams with the header clock changed");
        break;
      case FaultKind::kImuGarbage:
        t.effect = count_sentence(t.items, "bytes of noise written on the line");
        break;
      case FaultKind::kImuBadChecksum:
        t.effect = count_sentence(t.items, "messages with a wrong checksum");
        break;
      case FaultKind::kPpsLoss:
      case FaultKind::kPulseLoss:
      case FaultKind::kPpsStop:
      case FaultKind::kCanGone:
        t.effect = count_sentence(t.items, "frames lost on the CAN bus");
        break;
      case FaultKind::kImuUnplug: {
        char text[96];
        std::snprintf(text, sizeof text, "the pty gone for %.1f s, then a new one at the same link",
                      t.ended_recorded_s - t.began_recorded_s);
        t.effect = text;
        break;
      }
      case FaultKind::kImuMute: {
        char text[96];
        std::snprintf(text, sizeof text, "nothing on the line for %.1f s", t.ended_recorded_s - t.began_recorded_s);
        t.effect = text;
        break;
      }
      case FaultKind::kImuReboot:
        t.effect = "WakeUp on the line, the power-up sequence";
        break;
      default:
        break;
    }
    if (!t.began) t.effect = "never happened (no record or trigger after its time)";
    if (t.effect.empty()) {
      t.effect = "done";
    }
  }
  return out;
}

CameraFaultDecision FaultPlan::on_trigger(double t_s) {
  CameraFaultDecision d;
  for (std::size_t i = 0; i < timeline_.size(); ++i) {
    FaultTimeline& t = timeline_[i];
    const Fault& f = t.fault;
    if (!is_camera(f.kind) || camera_used_[i] || t_s < f.at_s) continue;
    camera_used_[i] = true;
    mark_began(i, t_s);
    mark_ended(i, t_s);
    t.items = 1;
    d.fault = i;
    if (f.kind == FaultKind::kLensFail) {
      d.missing_lens = static_cast<int>(f.number("lens"));
      t.effect = "lens " + std::to_string(*d.missing_lens) + " not staged";
    } else if (f.kind == FaultKind::kCaptureTimeout) {
      d.no_images = true;
      t.effect = "answered, no image staged";
    } else {
      d.no_answer = true;
      t.effect = "not answered";
    }
    return d;  // one camera fault per trigger
  }
  return d;
}

}  // namespace armap::replay
