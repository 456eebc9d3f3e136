// IMU: the emulator's bytes from the answer to the recording's first logged pulse on, against the
// start of the recording's imu.xbus.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <span>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/imu_pulse_pairing.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/io_error.hpp"
#include "recording_checks.hpp"
#include "whole_file.hpp"

namespace armap::replay::detail {

namespace {

namespace fs = std::filesystem;

// The unwrapped number (BundleReader's: counted from the bundle's first pulse) of the first pulse
// frame sent whose raw sequence is `raw`.
std::optional<std::uint64_t> sent_pulse_number(const SentLog& sent, std::uint16_t pulse_id, std::uint32_t raw) {
  bundle::CounterUnwrapper unwrap(32);
  for (const struct can_frame& f : sent.can_frames) {
    if ((f.can_id & CAN_SFF_MASK) != pulse_id || (f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0 ||
        f.len != 8) {
      continue;
    }
    const std::uint32_t seq = io::load_le32(f.data);
    const std::uint64_t n = unwrap.unwrap(seq);
    if (seq == raw) return n;
  }
  return std::nullopt;
}

// Length of the common prefix of a and b.
std::size_t common_prefix(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  const auto [ia, ib] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  (void)ib;
  return static_cast<std::size_t>(ia - a.begin());
}

// Writes this close before a line cut (unplug, mute, reboot) may have died in the pty unread.
constexpr auto kLineCutGrace = std::chrono::milliseconds(250);

bool just_before_a_cut(const SentLog& sent, std::chrono::steady_clock::time_point at) {
  return std::any_of(sent.imu_line_cuts.begin(), sent.imu_line_cuts.end(),
                     [&](auto cut) { return at <= cut && cut - at < kLineCutGrace; });
}

// Whether `recorded` begins with `write`, whole or from one of its preambles on (a recorder that
// starts at a message); the length matched, 0 when it does not.
std::size_t starts_with_write(std::span<const std::uint8_t> recorded, std::span<const std::uint8_t> write) {
  for (std::size_t from = 0; from < write.size(); ++from) {
    if (from > 0 && write[from] != 0xFA) continue;
    const auto tail = write.subspan(from);
    if (common_prefix(tail, recorded) == tail.size()) return tail.size();
  }
  return 0;
}

// Under IMU faults (line noise, damaged messages, unplug, mute, reboot) the emulator's writes are
// no longer the stream's chunks, and the daemon re-configures in between: each write it made in
// measurement state is looked for in the recording, in order, from where the previous one was
// found (at most 64 KiB ahead: what lies between is extra, e.g. a WakeUp the daemon read while
// measuring). A write missing within 250 ms before a line cut died in the line: counted apart.
StreamCheck check_imu_writes(const RecordingCheckInput& in, const std::vector<std::uint8_t>& recorded,
                             const std::string& path) {
  StreamCheck c;
  c.stream = "imu";
  c.unit = "bytes";
  const SentLog& sent = *in.sent;
  const std::vector<xsens::emulator::MeasurementWrite>& w = sent.imu_writes;
  const std::span<const std::uint8_t> rec(recorded);
  std::size_t first = 0, pos = 0;
  constexpr std::size_t kStartSearch = 2000;
  for (; first < std::min(w.size(), kStartSearch); ++first) {
    pos = starts_with_write(rec, w[first].bytes);
    if (pos > 0) break;
  }
  if (pos == 0) {
    c.ok = w.empty();
    if (!w.empty()) c.first_missing = path + " begins with none of the emulator's first " + std::to_string(first) + " writes";
    c.note = w.empty() ? "no IMU byte was sent in measurement state" : "";
    return c;
  }
  c.sent = c.found = pos;
  std::uint64_t lost_in_line = 0, while_configuring = 0;
  constexpr std::size_t kAhead = 64 * 1024;
  for (std::size_t j = first + 1; j < w.size(); ++j) {
    const std::vector<std::uint8_t>& b = w[j].bytes;
    c.sent += b.size();
    const auto window_end = rec.begin() + static_cast<std::ptrdiff_t>(std::min(rec.size(), pos + kAhead + b.size()));
    const auto at = std::search(rec.begin() + static_cast<std::ptrdiff_t>(pos), window_end, b.begin(), b.end());
    if (at != window_end) {
      const auto q = static_cast<std::size_t>(at - rec.begin());
      c.extra += q - pos;
      pos = q + b.size();
      c.found += b.size();
      continue;
    }
    if (!w[j].requested) {
      // The emulator's power-up fallback into measurement (after a replug or reboot nobody
      // answered in time): the daemon reads these while it configures the device and drops them
      // by design (it records the measurement it configured), so they are not a recording's duty.
      while_configuring += b.size();
      c.found += b.size();
      continue;
    }
    if (just_before_a_cut(sent, w[j].at)) {
      lost_in_line += b.size();
      c.found += b.size();  // accounted for: it never reached the host
      continue;
    }
    c.missing += b.size();
    if (c.first_missing.empty()) {
      c.first_missing = "write " + std::to_string(j - first + 1) + " of " + std::to_string(w.size() - first) + " (" +
                        std::to_string(b.size()) + " bytes) is not in " + path + " after offset " + std::to_string(pos);
    }
  }
  c.extra += recorded.size() - pos;
  c.ok = c.missing == 0;
  c.note = "compared write by write (IMU faults)";
  if (first > 0) c.note += "; " + std::to_string(first) + " writes before the recording began are not compared";
  if (lost_in_line > 0) c.note += "; " + std::to_string(lost_in_line) + " bytes written just before a line cut died in the line";
  if (while_configuring > 0) {
    c.note += "; " + std::to_string(while_configuring) +
              " bytes of the device's power-up measurement came while the daemon configured it (read, not recorded)";
  }
  return c;
}

}  // namespace

StreamCheck check_imu_recording(const RecordingCheckInput& in) {
  const SentLog& sent = *in.sent;
  if (sent.imu_faulted) {
    const std::string path = (fs::path(in.record_dir) / bundle::kImuXbus).string();
    return check_imu_writes(in, read_whole_file(path), path);
  }
  StreamCheck c;
  c.stream = "imu";
  c.unit = "bytes";
  const ImuStream& imu = *in.imu;
  const std::size_t n = std::min<std::size_t>(sent.imu_messages_written, imu.messages());
  if (n == 0) {
    c.note = "no IMU message was sent";
    return c;
  }
  const config::TimeServerConfig& ts = in.target_rig->time_server;
  const std::string can_path = (fs::path(in.record_dir) / bundle::kCanLog).string();
  bundle::PulseTimeline recorded_pulses(can_path, ts.ids.imu_pulse, ts.imu_pulse_hz);
  std::size_t k0 = 0;
  if (const auto first = recorded_pulses.first_seq()) {
    const auto u = sent_pulse_number(sent, ts.ids.imu_pulse, static_cast<std::uint32_t>(*first));
    if (!u) {
      c.ok = false;
      c.first_missing = "the first TS_IMU_PULSE in " + can_path + " (sequence " + std::to_string(*first) +
                        ") is none the replayer sent";
      return c;
    }
    while (k0 < n && !(sent.imu_pulses[k0].paired && sent.imu_pulses[k0].pulse_seq >= *u)) ++k0;
  } else {
    c.note = "the recording's can.log has no TS_IMU_PULSE: compared from the first message sent";
  }
  if (k0 == n) {
    c.note = "no message sent answers a pulse the recording logged";
    return c;
  }
  const std::span<const std::uint8_t> bytes(imu.bytes);
  const std::span<const std::uint8_t> expected = bytes.subspan(imu.chunk_begin(k0), imu.chunk_end[n - 1] - imu.chunk_begin(k0));
  const std::span<const std::uint8_t> from_message = bytes.subspan(imu.message_begin[k0], imu.chunk_end[n - 1] - imu.message_begin[k0]);
  const std::string path = (fs::path(in.record_dir) / bundle::kImuXbus).string();
  const std::vector<std::uint8_t> recorded = read_whole_file(path);
  c.sent = expected.size();
  std::span<const std::uint8_t> want = expected;
  std::size_t same = common_prefix(expected, recorded);
  if (same < expected.size() && common_prefix(from_message, recorded) == from_message.size()) {
    want = from_message;  // the recorder started at the message's preamble
    same = from_message.size();
  }
  c.found = same;
  c.extra = recorded.size() > same ? recorded.size() - same : 0;
  if (same < want.size()) {
    c.ok = false;
    c.missing = want.size() - same;  // from the first byte that differs on, nothing is known to be there
    c.extra = 0;
    // Which message the first differing byte belongs to.
    const std::size_t at = static_cast<std::size_t>(want.data() - bytes.data()) + same;
    std::size_t k = k0;
    while (k + 1 < n && imu.chunk_end[k] <= at) ++k;
    c.first_missing = "byte " + std::to_string(same) + " of " + std::to_string(want.size()) + " (in message " +
                      std::to_string(k - k0 + 1) + " of " + std::to_string(n - k0) + ", imu.xbus offset " +
                      std::to_string(at) + " of the bundle) is " +
                      (same < recorded.size() ? "different in " : "not in ") + path;
  }
  if (k0 > 0) {
    c.note = std::to_string(k0) + " messages sent before the recording's first logged pulse are not compared";
  }
  if (sent.imu_reconfigured) {
    c.note += std::string(c.note.empty() ? "" : "; ") + "the daemon configured the IMU again during the replay";
  }
  return c;
}

}  // namespace armap::replay::detail
