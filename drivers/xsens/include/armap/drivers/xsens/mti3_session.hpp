// The MTi-3 device session: opens the serial port, configures the device (WakeUp handling,
// GoToConfig, ReqDID, ReqFirmwareRevision, SetOutputConfiguration, SetSyncSettings,
// GoToMeasurement; each acknowledged with MID + 1, timed out and retried), then streams MTData2
// to the callbacks. Unplug/replug is survived: a hangup, a read error or the device path going
// away closes the port, and it is reopened with backoff and configured again.
//
// A state machine driven by poll, never blocking the caller for longer than one write: either
// call run_once() in a loop on the session's own thread, or put poll_fd() into your own poll()
// and call on_poll() with its revents (and at next_deadline()). Callbacks run on that thread;
// they are meant to push into SPSC rings and return.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "armap/core/imu_sample.hpp"
#include "armap/drivers/xsens/device_info.hpp"
#include "armap/drivers/xsens/mtdata2_values.hpp"
#include "armap/drivers/xsens/serial_port.hpp"
#include "armap/drivers/xsens/session_config.hpp"
#include "armap/drivers/xsens/session_events.hpp"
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

class Mti3Session {
 public:
  using Clock = std::chrono::steady_clock;

  Mti3Session(Mti3SessionConfig config, Mti3SessionCallbacks callbacks);

  // Waits at most `max_wait` for input or the next timer, then handles both.
  void run_once(std::chrono::milliseconds max_wait);

  // For an external poll loop: -1 while closed (then only the deadline matters).
  int poll_fd() const { return port_.fd(); }
  Clock::time_point next_deadline() const;
  void on_poll(short revents, Clock::time_point now);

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

  void try_open(Clock::time_point now);
  void read_available(Clock::time_point now);
  void handle_chunk(std::span<const std::uint8_t> chunk, Clock::time_point now);
  // Returns the stream offset where measurement bytes begin if this message started them.
  std::optional<std::uint64_t> handle_config_message(const io::XbusMessage& m, Clock::time_point now);
  void handle_measurement_message(const io::XbusMessage& m, HostNs host_ns, Clock::time_point now);
  void start_step(Step step, Clock::time_point now);
  void send_request(Clock::time_point now);
  void on_ack(const io::XbusMessage& m, Clock::time_point now);
  void on_timeout(Clock::time_point now);
  void fail_and_reopen(const std::string& why, Clock::time_point now);
  void disconnect(const std::string& why, Clock::time_point now);
  void set_state(SessionState to, const std::string& why);
  void emit(SessionEventKind kind, std::string text, std::uint8_t mid = 0, std::uint8_t code = 0);
  void absorb_framer_counts();
  std::uint8_t request_mid() const;

  Mti3SessionConfig config_;
  Mti3SessionCallbacks callbacks_;
  SerialPort port_;
  SessionState state_ = SessionState::kClosed;
  Step step_ = Step::kGoToConfig;
  int attempt_ = 0;
  Clock::time_point request_deadline_{};
  Clock::time_point reopen_at_{};
  std::chrono::milliseconds backoff_{0};
  Clock::time_point next_path_check_{};
  Clock::time_point last_data_{};
  bool silent_reported_ = false;
  Clock::time_point next_bad_message_report_{};
  std::uint64_t bad_messages_unreported_ = 0;

  io::XbusFramer framer_;
  std::uint64_t framer_garbage_seen_ = 0;
  std::uint64_t framer_bad_seen_ = 0;
  io::XbusMessage message_;
  Mtdata2Values values_;
  ImuSample sample_;
  DeviceIdentity device_;
  SessionStats stats_;
  std::array<std::uint8_t, 4096> read_buf_{};
  std::array<std::uint8_t, 4 * kMaxOutputEntries + 16> tx_payload_{};
  std::vector<std::uint8_t> tx_frame_;
};

}  // namespace armap::xsens
