// An MTi-3 on a pseudo-terminal, for tests and for the replayer (armap-replay feeds a recorded
// imu.xbus into a running daemon through it). It answers the configuration requests the way the
// device does (sensors.md §2.2-2.5: MID + 1 acks, DeviceID, FirmwareRevision, the applied output
// configuration echoed, Error 0x42 for what it refuses), says WakeUp after power-up and falls into
// measurement with its stored configuration if nobody answers WakeUpAck, and in measurement state
// sends MTData2 either from recorded bytes, one message per SYNC_IN pulse (SendLatest), or from
// generated samples. Faults on demand: silence, Error answers, line garbage, unplug/replug.
//
// Runs its own thread; every public member is safe to call from another thread.
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "armap/xsens/emulator/pseudo_terminal.hpp"
#include "armap/xsens/mtdata2_values.hpp"
#include "armap/xsens/output_configuration.hpp"
#include "armap/xsens/sync_settings.hpp"
#include "armap/io/xbus_framer.hpp"

namespace armap::xsens::emulator {

struct Mti3EmulatorOptions {
  std::string link_path{};  // e.g. <tmp>/armap-imu, mirroring /dev/armap-imu
  // Made-up identity in the MTi 1-series style (device ids 0x03xxxxxx are MTi-3s in XSP's
  // xsdeviceid.h numbering); firmware with build and svn fields as newer firmware sends.
  std::uint32_t device_id = 0x03880B2A;
  std::array<std::uint8_t, 3> firmware{1, 8, 2};
  std::uint32_t firmware_build = 37;
  std::uint32_t firmware_svn = 101500;
  bool answers = true;                          // false: a device that never says anything
  std::optional<std::uint8_t> error_for_mid{};  // answer this request with Error instead
  std::uint8_t error_code = 0x21;               // invalid parameter
  std::size_t garbage_before_answers = 0;       // random bytes in front of every answer
  std::size_t garbage_between_messages = 0;     // random bytes in front of every generated MTData2
  // > 0: in measurement, generate a sample at this rate on the emulator's own clock (as if the
  // time server pulsed SYNC_IN at that rate). 0: only pulse() / the pulse schedule send.
  double generate_hz = 0;
  std::chrono::milliseconds wake_up_window{500};  // after WakeUp, how long WakeUpAck is waited for
  std::uint32_t seed = 1;
  // When the pty is full because the reader stalls, a UART simply loses what does not fit (0, the
  // default). Tests that check every sample arrives give the reader this long before bytes drop,
  // so a loaded machine's scheduling stall is not mistaken for a framing loss.
  std::chrono::milliseconds full_wait{0};
};

enum class EmulatorState : std::uint8_t { kUnplugged, kWaking, kConfig, kMeasurement };

// One write on the line in measurement state (a message with what stood before it, or injected
// noise), as it went out: what a host reading the line gets, for checking its recording.
struct MeasurementWrite {
  std::vector<std::uint8_t> bytes;
  std::chrono::steady_clock::time_point at;
  std::uint64_t plug = 0;  // how many times the line was plugged in before (0: the first pty)
  // In a measurement a host asked for (GoToMeasurement acknowledged), not the power-up fallback
  // into measurement that nobody answered: a host still configuring reads those and drops them.
  bool requested = true;
};

class Mti3Emulator {
 public:
  using Clock = std::chrono::steady_clock;

  // Creates the pty and the link, says WakeUp, starts the thread. Throws std::system_error.
  explicit Mti3Emulator(Mti3EmulatorOptions options);
  ~Mti3Emulator();
  Mti3Emulator(const Mti3Emulator&) = delete;
  Mti3Emulator& operator=(const Mti3Emulator&) = delete;

  // Measurement output from recorded bytes (a capture bundle's imu.xbus): each pulse sends the
  // next Xbus message together with whatever bytes stood in front of it, so a host that reads
  // everything reads exactly `xbus`.
  void set_stream(std::vector<std::uint8_t> xbus);
  // One SYNC_IN pulse now.
  void pulse();
  // Pulses at these absolute times (an absolute schedule, so pacing never drifts).
  void schedule_pulses(std::vector<Clock::time_point> times);

  // Unplug: the link disappears and the line hangs up. Replug: a new pty at the same link, and
  // WakeUp as after power-up. Reboot: WakeUp on the current line (a brown-out).
  void unplug();
  void replug();
  void reboot();
  // Line noise now: these bytes on the line (in measurement state they are logged as a write).
  void inject(std::vector<std::uint8_t> bytes);
  // The next `count` messages go out with their checksum byte wrong.
  void corrupt_next_checksums(std::uint64_t count);
  // A device that stops answering: nothing on the line (its pulses' messages are lost, requests
  // unanswered) until unmuted.
  void set_muted(bool muted);

  EmulatorState state() const;
  std::string slave_path() const;
  OutputConfiguration applied_outputs() const;
  std::vector<SyncSetting> sync_settings() const;
  std::uint64_t requests(std::uint8_t mid) const;  // requests received with this MID
  std::uint64_t messages_sent() const;             // MTData2 sent
  std::size_t stream_messages_left() const;
  // Every byte written in measurement state since the last GoToMeasurement was acknowledged.
  std::vector<std::uint8_t> measurement_bytes() const;
  // Every write in measurement state since the emulator was made, across replugs and reboots.
  std::vector<MeasurementWrite> measurement_log() const;
  // Pulses whose recorded message was never sent: muted, or (after the stream began) unplugged,
  // rebooting or being configured again. The stream stays in step with the pulses.
  std::uint64_t messages_muted() const;
  // Waits until `pred(*this)` holds or `timeout` passes; polls every millisecond.
  bool wait_for(const std::function<bool(const Mti3Emulator&)>& pred, std::chrono::milliseconds timeout) const;

 private:
  enum class Op : std::uint8_t { kUnplug, kReplug, kReboot, kInject, kStop };

  void run();
  void do_op(Op op);
  void plug_in();
  void handle_input();
  void handle_request(const io::XbusMessage& m);
  void reply(std::uint8_t mid, std::span<const std::uint8_t> payload);
  void reply_error(std::uint8_t code);
  void send_pulse();
  void send_generated();
  void write_bytes(std::span<const std::uint8_t> bytes, bool measurement);
  void add_garbage(std::vector<std::uint8_t>& out, std::size_t n);
  void run_timers(Clock::time_point now);
  void wake_eventfd();
  Clock::time_point next_timer() const;

  Mti3EmulatorOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable op_done_;
  std::deque<Op> ops_;
  std::uint64_t ops_done_ = 0;
  std::uint64_t ops_queued_ = 0;
  std::uint64_t pulses_requested_ = 0;
  std::deque<Clock::time_point> schedule_;

  std::unique_ptr<PseudoTerminal> pty_;
  int wake_fd_ = -1;
  EmulatorState state_ = EmulatorState::kUnplugged;
  Clock::time_point wake_deadline_{};
  Clock::time_point next_generated_{};
  Clock::time_point clock_origin_;
  io::XbusFramer framer_;
  OutputConfiguration applied_;
  std::vector<SyncSetting> sync_;
  std::map<std::uint8_t, std::uint64_t> requests_;
  std::vector<std::vector<std::uint8_t>> stream_chunks_;
  std::size_t next_chunk_ = 0;
  std::vector<std::uint8_t> measurement_bytes_;
  std::vector<MeasurementWrite> measurement_log_;
  std::deque<std::vector<std::uint8_t>> injections_;
  std::uint64_t corrupt_checksums_ = 0;
  bool muted_ = false;
  bool measurement_requested_ = false;  // the current measurement state came from GoToMeasurement
  std::uint64_t messages_muted_ = 0;
  bool stream_begun_ = false;  // a recorded message has been sent in measurement
  std::uint64_t plugs_ = 0;
  std::uint64_t messages_sent_ = 0;
  Mtdata2Values generated_;
  std::mt19937 rng_;
  std::thread thread_;
};

}  // namespace armap::xsens::emulator
