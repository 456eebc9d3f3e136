#include "replay_report.hpp"

#include <cinttypes>
#include <cstdio>
#include <string>

#include "armap/tools/json_output.hpp"

namespace armap::tools::replay_report {

namespace {

using replay::LatenessHistogram;
using replay::ReplaySummary;

double ms(std::chrono::nanoseconds d) { return static_cast<double>(d.count()) * 1e-6; }

struct LidarTotals {
  std::uint64_t msop = 0, difop = 0, bytes = 0;
  std::string src, dst;
};

// Per lidar of the target rig, in its order: the two sockets' counts added up.
std::vector<std::pair<std::string, LidarTotals>> lidar_totals(const ReplaySummary& s) {
  std::vector<std::pair<std::string, LidarTotals>> out;
  for (std::size_t i = 0; i < s.lidar_routes.size(); ++i) {
    const replay::LidarSocketRoute& r = s.lidar_routes[i];
    if (out.empty() || out.back().first != r.lidar_id) {
      out.push_back({r.lidar_id, {}});
      out.back().second.src = io::format_ipv4(r.src.ip);
      out.back().second.dst = io::format_ipv4(r.dst.ip);
    }
    const replay::LidarSocketStats st = i < s.lidar_sockets.size() ? s.lidar_sockets[i] : replay::LidarSocketStats{};
    (r.difop ? out.back().second.difop : out.back().second.msop) += st.datagrams;
    out.back().second.bytes += st.bytes;
  }
  return out;
}

nlohmann::json lateness_json(const LatenessHistogram& h) {
  return {{"sends", h.count()},
          {"p50_ms", ms(h.quantile(0.5))},
          {"p99_ms", ms(h.quantile(0.99))},
          {"max_ms", ms(h.max())}};
}

void print_summary(const ReplaySummary& s) {
  std::printf("bundle     %s: %.1f s recorded, played at %s in %.2f s\n", s.bundle.c_str(), s.recorded_s,
              replay::to_string(s.speed).c_str(), s.wall_s);
  for (const auto& [id, t] : lidar_totals(s)) {
    std::printf("%-10s %" PRIu64 " datagrams (%" PRIu64 " MSOP, %" PRIu64 " DIFOP), %" PRIu64 " bytes, %s -> %s\n",
                id.c_str(), t.msop + t.difop, t.msop, t.difop, t.bytes, t.src.c_str(), t.dst.c_str());
  }
  if (s.lidar_unrouted) std::printf("           %" PRIu64 " datagrams of no lidar of the daemon's rig, not sent\n", s.lidar_unrouted);
  if (s.imu.configured) {
    std::printf("imu        %" PRIu64 " messages, %" PRIu64 " bytes (configured by the daemon %.2f s after the start)\n",
                s.imu.messages_sent, s.imu.bytes_sent, s.imu.configured_after_s);
  } else {
    std::printf("imu        not configured by the daemon: none of %" PRIu64 " messages sent\n", s.imu.messages_not_sent);
  }
  std::printf("can        %" PRIu64 " frames, %" PRIu64 " retries (receiver full); not replayed from can.log: %" PRIu64
              " host frames (%" PRIu64 " capture requests due for the operator), %" PRIu64
              " recorded TS_CAM_FIRED (triggers are answered live)\n",
              s.can.frames_sent, s.can.send_retries, s.can.host_frames_skipped, s.can.captures_due,
              s.can.recorded_fired_skipped);
  std::printf("camera     %" PRIu64 " triggers, %" PRIu64 " answered, %" PRIu64 " images staged", s.camera.triggers,
              s.camera.answered, s.camera.images_staged);
  if (!s.camera.capture_ids.empty()) {
    std::printf(" (captures");
    for (const std::uint32_t id : s.camera.capture_ids) std::printf(" %u", id);
    std::printf(")");
  }
  std::printf("\n");
  if (s.speed.max) {
    std::printf("lateness   none at max speed: %.1fx the recorded pace\n", s.wall_s > 0 ? s.recorded_s / s.wall_s : 0.0);
  } else {
    const LatenessHistogram& a = s.lateness.all;
    std::printf("lateness   p50 %.3f ms, p99 %.3f ms, max %.3f ms over %" PRIu64 " sends (p99: lidar %.3f, imu %.3f, can %.3f ms)\n",
                ms(a.quantile(0.5)), ms(a.quantile(0.99)), ms(a.max()), a.count(), ms(s.lateness.lidar.quantile(0.99)),
                ms(s.lateness.imu.quantile(0.99)), ms(s.lateness.can.quantile(0.99)));
  }
  for (const std::string& d : s.dropped_tails) std::printf("dropped    %s\n", d.c_str());
  for (const std::string& w : s.warnings) std::printf("warning    %s\n", w.c_str());
  if (s.aborted) std::printf("ABORTED    %s\n", s.abort_reason.c_str());
}

}  // namespace

namespace {

nlohmann::json fault_json(const replay::FaultTimeline& t) {
  nlohmann::json j = {{"spec", t.fault.text},           {"kind", replay::to_string(t.fault.kind)},
                      {"device", replay::device_of(t.fault.kind)}, {"at_s", t.fault.at_s},
                      {"for_s", t.fault.for_s},        {"began", t.began},
                      {"ended", t.ended},              {"items", t.items},
                      {"effect", t.effect}};
  if (t.began) {
    j["began_recorded_s"] = t.began_recorded_s;
    j["began_host_ns"] = t.began_host_ns;
  }
  if (t.ended) {
    j["ended_recorded_s"] = t.ended_recorded_s;
    j["ended_host_ns"] = t.ended_host_ns;
  }
  return j;
}

void print_faults(const std::vector<replay::FaultTimeline>& faults) {
  bool first = true;
  for (const replay::FaultTimeline& t : faults) {
    char when[64] = "never began";
    if (t.began) std::snprintf(when, sizeof when, "%.2f-%.2f s", t.began_recorded_s, t.ended ? t.ended_recorded_s : -1.0);
    std::printf("%-10s %-32s %s: %s\n", first ? "faults" : "", t.fault.text.c_str(), when, t.effect.c_str());
    first = false;
  }
}

}  // namespace

void print_text(const replay::ReplayRunResult& r) {
  if (r.summary) print_summary(*r.summary);
  print_faults(r.faults);
  if (r.summary) std::printf("network    %s\n", replay::to_string(r.network));
  if (r.daemon && !r.daemon->command.empty()) {
    const replay::DaemonOutcome& d = *r.daemon;
    std::printf("daemon     %s (pid %ld): ", d.program.c_str(), d.pid);
    if (d.ready) std::printf("READY=1 after %.2f s, ", d.ready_after_s);
    std::printf("%s%s\n", d.exit_description.c_str(), d.stopping_seen ? " (STOPPING=1 seen)" : "");
  }
  if (r.recording) {
    bool first = true;
    for (const replay::StreamCheck& c : r.recording->streams) {
      const std::string missing = c.ok ? ", ok" : ", MISSING " + std::to_string(c.missing);
      const std::string extra = c.extra ? ", " + std::to_string(c.extra) + " extra (recorded, not sent)" : "";
      std::printf("%-10s %-14s %" PRIu64 " of %" PRIu64 " %s recorded%s%s\n", first ? "recording" : "",
                  c.stream.c_str(), c.found, c.sent, c.unit.c_str(), missing.c_str(), extra.c_str());
      if (!c.first_missing.empty()) std::printf("%-10s %-14s first missing: %s\n", "", "", c.first_missing.c_str());
      if (!c.note.empty()) std::printf("%-10s %-14s %s\n", "", "", c.note.c_str());
      first = false;
    }
  }
}

nlohmann::json to_json(const replay::ReplayRunResult& r) {
  nlohmann::json j = json_document("armap-replay");
  j["ok"] = r.ok();
  j["network"] = replay::to_string(r.network);
  j["notes"] = r.notes;
  if (!r.refusal.empty()) j["refusal"] = r.refusal;
  j["faults"] = nlohmann::json::array();
  for (const replay::FaultTimeline& t : r.faults) j["faults"].push_back(fault_json(t));
  if (r.summary) {
    const ReplaySummary& s = *r.summary;
    j["bundle"] = s.bundle;
    j["speed"] = replay::to_string(s.speed);
    j["recorded_s"] = s.recorded_s;
    j["wall_s"] = s.wall_s;
    nlohmann::json lidars = nlohmann::json::array();
    for (const auto& [id, t] : lidar_totals(s)) {
      lidars.push_back({{"id", id}, {"src", t.src}, {"dst", t.dst}, {"datagrams", t.msop + t.difop}, {"msop", t.msop},
                        {"difop", t.difop}, {"bytes", t.bytes}});
    }
    j["lidars"] = lidars;
    j["lidar_unrouted"] = s.lidar_unrouted;
    j["imu"] = {{"configured", s.imu.configured},     {"configured_after_s", s.imu.configured_after_s},
                {"messages", s.imu.messages_sent},    {"bytes", s.imu.bytes_sent},
                {"messages_not_sent", s.imu.messages_not_sent}, {"bytes_not_played", s.imu.bytes_not_played},
                {"reconfigured", s.imu.reconfigured}};
    j["can"] = {{"frames", s.can.frames_sent},
                {"retries", s.can.send_retries},
                {"host_frames_skipped", s.can.host_frames_skipped},
                {"recorded_fired_skipped", s.can.recorded_fired_skipped},
                {"captures_due", s.can.captures_due},
                {"unusable_records", s.can.unusable_records},
                {"frames_received_other", s.can.frames_received_other}};
    j["camera"] = {{"triggers", s.camera.triggers},
                   {"answered", s.camera.answered},
                   {"images_staged", s.camera.images_staged},
                   {"triggers_without_images", s.camera.triggers_without_images},
                   {"triggers_before_pps", s.camera.triggers_before_pps},
                   {"capture_ids", s.camera.capture_ids}};
    if (!s.speed.max) {
      j["lateness"] = {{"all", lateness_json(s.lateness.all)},
                       {"lidar", lateness_json(s.lateness.lidar)},
                       {"imu", lateness_json(s.lateness.imu)},
                       {"can", lateness_json(s.lateness.can)}};
    }
    j["dropped_tails"] = s.dropped_tails;
    j["faults_effect"] = {{"lidar_datagrams_dropped", s.lidar_datagrams_dropped_by_faults},
                          {"can_frames_dropped", s.can_frames_dropped_by_faults},
                          {"triggers_unanswered", s.triggers_unanswered_by_faults}};
    j["warnings"] = s.warnings;
    j["aborted"] = s.aborted;
    if (s.aborted) j["abort_reason"] = s.abort_reason;
  }
  if (r.daemon) {
    const replay::DaemonOutcome& d = *r.daemon;
    j["daemon"] = {{"program", d.program},       {"command", d.command},
                   {"pid", d.pid},               {"ready", d.ready},
                   {"ready_after_s", d.ready_after_s}, {"stopping_seen", d.stopping_seen},
                   {"exit", d.exit_description}, {"failure", d.failure}};
  }
  if (r.recording) {
    nlohmann::json streams = nlohmann::json::array();
    for (const replay::StreamCheck& c : r.recording->streams) {
      streams.push_back({{"stream", c.stream}, {"unit", c.unit}, {"ok", c.ok}, {"sent", c.sent}, {"found", c.found},
                         {"missing", c.missing}, {"extra", c.extra}, {"first_missing", c.first_missing}, {"note", c.note}});
    }
    j["recording"] = {{"ok", r.recording->ok()}, {"streams", streams}};
  }
  return j;
}

}  // namespace armap::tools::replay_report
