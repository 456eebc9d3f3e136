// can.log: every line a classic frame from the time server (or the host's trigger) exactly as
// rig.md's table defines it, in host-time order, with a consistent pulse and PPS timeline.
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <optional>
#include <vector>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/imu_pulse_pairing.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/candump_writer.hpp"
#include "check_context.hpp"

namespace armap::bundle::check {
namespace {

struct PendingFired {
  std::uint8_t capture_id;
  std::uint32_t us;
  HostNs host_ns;
};

// TST of an event stamped "µs since the last PPS edge": the reference PPS's TST plus the whole
// seconds between that PPS and the event's own PPS, counted on the host clock (which bridges lost
// PPS frames, and events before the first PPS of the log), plus the offset.
TstUs fired_tst(TstUs pps_tst, HostNs pps_host_ns, std::uint32_t us, HostNs event_host_ns) {
  const double secs = static_cast<double>(event_host_ns - pps_host_ns) * 1e-9 - us * 1e-6;
  return pps_tst + static_cast<TstUs>(std::llround(secs)) * kUsPerSecond + us;
}

std::string hex_id(std::uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03X", id);
  return buf;
}

}  // namespace

void check_can_stream(CheckContext& ctx) {
  const auto& ids = ctx.rig.time_server.ids;
  const std::map<std::uint32_t, std::pair<const char*, int>> expected_dlc = {
      {ids.pps, {"TS_PPS", 8}},
      {ids.imu_pulse, {"TS_IMU_PULSE", 8}},
      {ids.cam_fired, {"TS_CAM_FIRED", 8}},
      {ids.status, {"TS_STATUS", 8}},
      {ids.cam_trigger, {"HOST_CAM_TRIGGER", 2}}};
  std::map<std::uint32_t, std::uint64_t> per_id;
  StreamCount& count = ctx.streams[kCanLog];
  count.record_name = "line";
  bool have_pulse = false, have_pps = false, have_prev = false;
  std::uint32_t last_pulse_raw = 0;
  std::uint64_t pulse_span = 0, pulse_gaps = 0, off_phase = 0, pps_gaps = 0;
  TstUs last_pps_tst = 0;
  HostNs last_pps_host = 0, prev_host = 0;
  std::uint64_t status_frames = 0, locked_frames = 0;
  std::map<std::uint8_t, HostNs> open_triggers;
  std::vector<PendingFired> pending_fired;
  std::uint64_t triggers = 0;
  std::optional<io::CandumpReader> reader;
  try {
    reader.emplace(ctx.path(kCanLog));
    io::CanLogRecord r;
    std::uint64_t line = 0;
    while (reader->next(r)) {
      ++line;
      const std::string where = std::string(kCanLog) + " frame " + std::to_string(line) + ": ";
      if (!have_prev) ctx.can_first_host_ns = r.host_ns;
      if (have_prev && r.host_ns < prev_host) ctx.report.error("can-order", where + "host time goes backwards");
      prev_host = r.host_ns;
      have_prev = true;
      ctx.can_last_host_ns = r.host_ns;
      if (r.interface != ctx.rig.time_server.can_interface) {
        ctx.report.error("can-iface", where + "interface '" + r.interface + "', the rig names '" +
                                          ctx.rig.time_server.can_interface + "'");
      }
      if (r.extended || r.rtr) {
        ctx.report.error("can-kind",
                         where + "extended or remote frame; the time server sends classic 11-bit data frames");
        continue;
      }
      const auto it = expected_dlc.find(r.can_id);
      if (it == expected_dlc.end()) {
        ctx.report.error("can-id", where + "unknown id " + hex_id(r.can_id));
        continue;
      }
      ++per_id[r.can_id];
      if (r.dlc != it->second.second) {
        ctx.report.error("can-dlc", where + it->second.first + " with DLC " + std::to_string(r.dlc) + ", expected " +
                                        std::to_string(it->second.second));
        continue;
      }
      if (r.can_id == ids.pps) {
        const auto tst = static_cast<TstUs>(io::load_le64(r.data.data()));
        if (have_pps) {
          const TstUs step = tst - last_pps_tst;
          if (step <= 0 || step % kUsPerSecond != 0) {
            ctx.report.error("can-pps",
                             where + "TS_PPS steps by " + std::to_string(step) + " µs (expected whole seconds)");
          } else if (step > kUsPerSecond) {
            pps_gaps += static_cast<std::uint64_t>(step / kUsPerSecond - 1);
          }
        } else {
          ctx.first_pps_tst_us = tst;
        }
        ctx.last_pps_tst_us = tst;
        last_pps_tst = tst;
        last_pps_host = r.host_ns;
        have_pps = true;
        for (const PendingFired& f : pending_fired) {
          ctx.cam_fired.emplace_back(f.capture_id, fired_tst(tst, r.host_ns, f.us, f.host_ns));
        }
        pending_fired.clear();
      } else if (r.can_id == ids.imu_pulse) {
        const std::uint32_t raw = io::load_le32(r.data.data() + 0);
        const std::uint32_t us = io::load_le32(r.data.data() + 4);
        if (us > 999999)
          ctx.report.error("can-us", where + "TS_IMU_PULSE µs since PPS " + std::to_string(us) + " > 999999");
        const auto period_us = static_cast<std::uint32_t>(kUsPerSecond / std::max(1, ctx.rig.time_server.imu_pulse_hz));
        if (us % period_us != 0) ++off_phase;
        // rig.md: +1 per pulse. A repeat or a step back is no loss: it breaks the IMU pairing
        // (which counts pulses forward from the first), so it is an error, not a wrap.
        const CounterStep step = counter_step(last_pulse_raw, raw, 32);
        if (!have_pulse) {
          pulse_span = 1;
        } else if (step.repeated) {
          ctx.report.error("can-pulse-seq", where + "TS_IMU_PULSE sequence " + std::to_string(raw) +
                                                " repeats (the time server counts +1 per pulse)");
        } else if (step.backwards) {
          ctx.report.error("can-pulse-seq", where + "TS_IMU_PULSE sequence goes back by " +
                                                std::to_string(step.back_by) + ", from " +
                                                std::to_string(last_pulse_raw) + " to " + std::to_string(raw));
        } else {
          pulse_gaps += step.missing;
          pulse_span += step.missing + 1;
        }
        if (!have_pulse || !step.repeated) last_pulse_raw = raw;  // after a step back, count from there
        have_pulse = true;
        ++ctx.imu_pulses_logged;
      } else if (r.can_id == ids.cam_fired) {
        const std::uint32_t us = io::load_le32(r.data.data() + 4);
        if (us > 999999)
          ctx.report.error("can-us", where + "TS_CAM_FIRED µs since PPS " + std::to_string(us) + " > 999999");
        if (!have_pps) {
          // Fired before the first logged PPS (the recording began mid-second): resolved against
          // the first PPS once it comes.
          pending_fired.push_back({r.data[0], us, r.host_ns});
        } else {
          ctx.cam_fired.emplace_back(r.data[0], fired_tst(last_pps_tst, last_pps_host, us, r.host_ns));
        }
        open_triggers.erase(r.data[0]);
      } else if (r.can_id == ids.status) {
        ++status_frames;
        if (r.data[0] & 0x01) ++locked_frames;
      } else if (r.can_id == ids.cam_trigger) {
        ++triggers;
        open_triggers[r.data[0]] = r.host_ns;
      }
    }
    count.tail = reader->tail();
  } catch (const std::exception& e) {
    ctx.report.error("can-parse", e.what());
  }
  if (reader) count.records = reader->records();  // those read before a parse error too
  for (const auto& [id, host] : open_triggers) {
    ctx.report.warning("can-trigger",
                       "HOST_CAM_TRIGGER for capture " + std::to_string(id) + " has no TS_CAM_FIRED answer");
  }
  if (!pending_fired.empty())
    ctx.report.warning("can-fired", "TS_CAM_FIRED frames with no TS_PPS in the log: their TST cannot be known");
  if (have_pulse) ctx.imu_pulse_span = pulse_span;
  if (pulse_gaps > 0)
    ctx.report.warning("can-loss", std::to_string(pulse_gaps) + " TS_IMU_PULSE frames missing (sequence gaps)");
  if (pps_gaps > 0) ctx.report.warning("can-loss", std::to_string(pps_gaps) + " TS_PPS frames missing");
  if (off_phase > 0)
    ctx.report.warning("can-phase", std::to_string(off_phase) + " TS_IMU_PULSE frames not on the pulse grid");
  if (!have_pps) ctx.report.error("can-pps", "can.log holds no TS_PPS frame");
  if (!have_pulse) ctx.report.error("can-pulse", "can.log holds no TS_IMU_PULSE frame");
  const double span_s = static_cast<double>(ctx.can_last_host_ns - ctx.can_first_host_ns) * 1e-9;
  ctx.report.figure("can frames", fmt_count(count.records));
  for (const auto& [id, it] : expected_dlc) {
    const std::uint64_t n = per_id.count(id) ? per_id[id] : 0;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%llu (%.2f/s)", static_cast<unsigned long long>(n), span_s > 0 ? n / span_s : 0.0);
    ctx.report.figure(std::string("can ") + it.first, buf);
  }
  ctx.report.figure("can lost pulses", fmt_count(pulse_gaps));
  if (status_frames > 0)
    ctx.report.figure("gnss locked", fmt_count(locked_frames) + " of " + fmt_count(status_frames) + " status frames");
  ctx.report.figure("camera triggers", fmt_count(triggers));
}

}  // namespace armap::bundle::check
