// The MTi-3 session's protocol, without I/O: configure the device (WakeUp handling, GoToConfig,
// ReqDID, ReqFirmwareRevision, SetOutputConfiguration, SetSyncSettings, GoToMeasurement; each
// acknowledged with MID + 1, timed out and retried), then stream MTData2 to the callbacks; after a
// failed request or a lost line, ask for the port again with backoff and configure from the top.
//
// Pure: bytes and port events in, each with `now` (the caller's clock: steady_clock in
// Mti3Session, any virtual time in tests) and the host time to stamp data with; bytes to write
// (output()), callbacks and timers (next_deadline()) out. The port is wanted while state() is not
// kClosed; when closed, the owner opens it again at reopen_at() and reports how that went.
// Mti3Session is the shell that does this over a SerialPort.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "armap/types/imu_sample.hpp"
#include "armap/xsens/device_info.hpp"
#include "armap/xsens/mtdata2_values.hpp"
#include "armap/xsens/session_config.hpp"
#include "armap/xsens/session_events.hpp"
#include "armap/io/xbus_framer.hpp"

namespace armap::xsens {

struct Mti3SessionCallbacks {
  // One complete rig sample (every output rig.md names was present), with all decoded values.
  std::function<void(const ImuSample&, const Mtdata2Values&)> on_sample;
  // Every byte read in measurement state, exactly as read, starting right after the
  // GoToMeasurement acknowledgement: what the recorder writes to imu.xbus.
  std::function<void(std::span<const std::uint8_t>, HostNs host_ns)> on_raw;
  std::function<void(const SessionEvent&)> on_event;
};

struct DeviceIdentity {
  std::optional<std::uint32_t> device_id;
  std::optional<FirmwareRevision> firmware;
};

class Mti3SessionMachine {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;

  // Closed, with the first open due at `start`.
  Mti3SessionMachine(Mti3SessionConfig config, Mti3SessionCallbacks callbacks, TimePoint start);

  // The port was opened: configure from GoToConfig on.
  void on_opened(TimePoint now);
  // Opening failed (`error` names the path and the errno): try again after the backoff.
  void on_open_failed(const std::string& error, TimePoint now);
  // Bytes read from the line; `host_ns` stamps the samples and raw bytes they hold.
  void on_bytes(std::span<const std::uint8_t> bytes, TimePoint now, HostNs host_ns);
  // The line is gone (hangup, read or write error, the device path vanished): close, and reopen
  // after the shortest backoff (an unplug is not the device's fault).
  void on_line_lost(const std::string& why, TimePoint now);
  // Timers (ack timeout, silence while measuring): call at or after next_deadline().
  void on_tick(TimePoint now);

  // When on_tick() (or, while closed, the next open) is due.
  TimePoint next_deadline() const;
  TimePoint reopen_at() const { return reopen_at_; }
  // Bytes to send to the device, in order; the owner writes them all, then clear_output().
  std::span<const std::uint8_t> output() const { return output_; }
  void clear_output() { output_.clear(); }

  SessionState state() const { return state_; }
  const SessionStats& stats() const { return stats_; }
  const DeviceIdentity& device() const { return device_; }
  const Mti3SessionConfig& config() const { return config_; }

 private:
  enum class Step : std::uint8_t {
    kGoToConfig,
    kReqDid,
    kReqFirmware,
    kSetOutputConfiguration,
    kSetSyncSettings,
    kGoToMeasurement,
  };

  // Returns the stream offset where measurement bytes begin if this message started them.
  std::optional<std::uint64_t> handle_config_message(const io::XbusMessage& m, TimePoint now);
  void handle_measurement_message(const io::XbusMessage& m, HostNs host_ns, TimePoint now);
  void start_step(Step step, TimePoint now);
  void send_request(TimePoint now);
  void send(std::uint8_t mid, std::span<const std::uint8_t> payload);
  void on_ack(const io::XbusMessage& m, TimePoint now);
  void on_timeout(TimePoint now);
  void fail_and_reopen(const std::string& why, TimePoint now);
  void close(std::chrono::milliseconds backoff, TimePoint now);
  void set_state(SessionState to, const std::string& why);
  void emit(SessionEventKind kind, std::string text, std::uint8_t mid = 0, std::uint8_t code = 0);
  void absorb_framer_counts();
  std::chrono::milliseconds next_failure_backoff() const;
  std::uint8_t request_mid() const;

  Mti3SessionConfig config_;
  Mti3SessionCallbacks callbacks_;
  SessionState state_ = SessionState::kClosed;
  Step step_ = Step::kGoToConfig;
  int attempt_ = 0;
  TimePoint request_deadline_{};
  TimePoint reopen_at_{};
  std::chrono::milliseconds backoff_{0};
  TimePoint last_data_{};
  bool silent_reported_ = false;
  TimePoint next_bad_message_report_{};
  std::uint64_t bad_messages_unreported_ = 0;

  io::XbusFramer framer_;
  std::uint64_t framer_garbage_seen_ = 0;
  std::uint64_t framer_bad_seen_ = 0;
  io::XbusMessage message_;
  Mtdata2Values values_;
  ImuSample sample_;
  DeviceIdentity device_;
  SessionStats stats_;
  std::array<std::uint8_t, 4 * kMaxOutputEntries + 16> tx_payload_{};
  std::vector<std::uint8_t> output_;
};

}  // namespace armap::xsens
