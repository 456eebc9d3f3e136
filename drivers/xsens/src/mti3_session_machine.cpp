#include "armap/xsens/mti3_session_machine.hpp"

#include <algorithm>
#include <cstdio>

#include "armap/xsens/device_error.hpp"
#include "armap/xsens/imu_sample_from_mtdata2.hpp"
#include "armap/xsens/message_ids.hpp"
#include "armap/xsens/mtdata2_parser.hpp"
#include "armap/io/xbus_message.hpp"

namespace armap::xsens {

namespace {

std::string hex8(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", static_cast<unsigned>(v));
  return buf;
}

std::string mid_text(std::uint8_t m) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(m));
  std::string n(mid::name(m));
  return (n.empty() ? std::string("MID") : n) + " (" + buf + ")";
}

std::string outputs_text(const OutputConfiguration& c) {
  std::string s;
  for (const auto& e : c.view()) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%s%04X@%u", s.empty() ? "" : " ", static_cast<unsigned>(e.data_id),
                  static_cast<unsigned>(e.rate_hz));
    s += buf;
  }
  return s.empty() ? "(none)" : s;
}

std::size_t frame_bytes(const io::XbusMessage& m) { return m.payload.size() + (m.payload.size() >= 255 ? 7 : 5); }

}  // namespace

Mti3SessionMachine::Mti3SessionMachine(Mti3SessionConfig config, Mti3SessionCallbacks callbacks, TimePoint start)
    : config_(std::move(config)), callbacks_(std::move(callbacks)), reopen_at_(start) {
  message_.payload.reserve(io::kXbusMaxPayload);
  output_.reserve(io::kXbusMaxPayload + 7);
}

Mti3SessionMachine::TimePoint Mti3SessionMachine::next_deadline() const {
  if (state_ == SessionState::kClosed) return reopen_at_;
  TimePoint t = TimePoint::max();
  if (state_ == SessionState::kConfiguring) t = std::min(t, request_deadline_);
  if (state_ == SessionState::kMeasuring && !silent_reported_) t = std::min(t, last_data_ + config_.data_timeout);
  return t;
}

void Mti3SessionMachine::on_tick(TimePoint now) {
  if (state_ == SessionState::kConfiguring && now >= request_deadline_) on_timeout(now);
  if (state_ == SessionState::kMeasuring && !silent_reported_ && now - last_data_ >= config_.data_timeout) {
    silent_reported_ = true;
    emit(SessionEventKind::kNoData, "measuring but no bytes for " + std::to_string(config_.data_timeout.count()) +
                                        " ms (is the time server pulsing SYNC_IN?)");
  }
}

std::chrono::milliseconds Mti3SessionMachine::next_failure_backoff() const {
  return backoff_.count() == 0 ? config_.reopen_backoff_min : std::min(2 * backoff_, config_.reopen_backoff_max);
}

void Mti3SessionMachine::on_open_failed(const std::string& error, TimePoint now) {
  backoff_ = next_failure_backoff();
  reopen_at_ = now + backoff_;
  emit(SessionEventKind::kOpenFailed, error + "; next try in " + std::to_string(backoff_.count()) + " ms");
}

void Mti3SessionMachine::on_opened(TimePoint now) {
  ++stats_.opens;
  framer_ = io::XbusFramer();
  framer_garbage_seen_ = 0;
  framer_bad_seen_ = 0;
  device_ = {};
  output_.clear();
  set_state(SessionState::kConfiguring, "opened " + config_.device_path);
  start_step(Step::kGoToConfig, now);
}

void Mti3SessionMachine::on_bytes(std::span<const std::uint8_t> chunk, TimePoint now, HostNs host_ns) {
  if (state_ == SessionState::kClosed) return;
  stats_.bytes_read += chunk.size();
  const std::uint64_t chunk_base = framer_.stream_bytes();
  if (state_ == SessionState::kMeasuring) {
    stats_.measurement_bytes += chunk.size();
    if (callbacks_.on_raw) callbacks_.on_raw(chunk, host_ns);
    if (silent_reported_) {
      silent_reported_ = false;
      emit(SessionEventKind::kDataResumed, "bytes again");
    }
  }
  last_data_ = now;
  framer_.push(chunk);
  while (state_ != SessionState::kClosed && framer_.next(message_)) {
    if (state_ == SessionState::kMeasuring) {
      handle_measurement_message(message_, host_ns, now);
    } else if (state_ == SessionState::kConfiguring) {
      if (const auto start = handle_config_message(message_, now)) {
        const auto skip = static_cast<std::size_t>(*start - chunk_base);
        const auto rest = chunk.subspan(std::min(skip, chunk.size()));
        stats_.measurement_bytes += rest.size();
        if (callbacks_.on_raw && !rest.empty()) callbacks_.on_raw(rest, host_ns);
      }
    }
  }
  if (state_ != SessionState::kClosed) absorb_framer_counts();
}

std::uint8_t Mti3SessionMachine::request_mid() const {
  switch (step_) {
    case Step::kGoToConfig:
      return mid::kGoToConfig;
    case Step::kReqDid:
      return mid::kReqDid;
    case Step::kReqFirmware:
      return mid::kReqFirmwareRevision;
    case Step::kSetOutputConfiguration:
      return mid::kSetOutputConfiguration;
    case Step::kSetSyncSettings:
      return mid::kSetSyncSettings;
    case Step::kGoToMeasurement:
      return mid::kGoToMeasurement;
  }
  return 0;
}

std::optional<std::uint64_t> Mti3SessionMachine::handle_config_message(const io::XbusMessage& m, TimePoint now) {
  if (m.mid == mid::kWakeUp) {
    // Answering keeps the device in Config state (sensors.md §2.2); then configure from the top.
    emit(SessionEventKind::kWakeUp, "device sent WakeUp; answering WakeUpAck");
    send(mid::kWakeUpAck, {});
    start_step(Step::kGoToConfig, now);
    return std::nullopt;
  }
  if (m.mid == mid::kError) {
    const DeviceError e = parse_device_error(m.payload);
    ++stats_.device_errors;
    emit(SessionEventKind::kDeviceError, describe(e), request_mid(), e.code);
    if (e.valid && is_asynchronous_notice(e.code)) return std::nullopt;
    fail_and_reopen(mid_text(request_mid()) + " answered with " + describe(e), now);
    return std::nullopt;
  }
  if (m.mid == mid::kMtData2) {
    ++stats_.config_state_messages;
    return std::nullopt;
  }
  if (m.mid != mid::ack_of(request_mid())) return std::nullopt;  // e.g. a late answer to a resent request
  const bool starts_measurement = step_ == Step::kGoToMeasurement;
  on_ack(m, now);
  if (starts_measurement && state_ == SessionState::kMeasuring) return m.stream_offset + frame_bytes(m);
  return std::nullopt;
}

void Mti3SessionMachine::on_ack(const io::XbusMessage& m, TimePoint now) {
  switch (step_) {
    case Step::kGoToConfig:
      start_step(Step::kReqDid, now);
      return;
    case Step::kReqDid:
      device_.device_id = parse_device_id(m.payload);
      if (!device_.device_id) {
        emit(SessionEventKind::kConfigMismatch,
             "DeviceID answer of " + std::to_string(m.payload.size()) + " bytes, expected 4 or 8");
      }
      start_step(Step::kReqFirmware, now);
      return;
    case Step::kReqFirmware: {
      device_.firmware = parse_firmware_revision(m.payload);
      std::string text = "device id " + (device_.device_id ? hex8(*device_.device_id) : std::string("unknown"));
      text += ", firmware " + (device_.firmware ? device_.firmware->text()
                                                : "unreadable (" + std::to_string(m.payload.size()) + " bytes)");
      emit(SessionEventKind::kDeviceInfo, text);
      start_step(Step::kSetOutputConfiguration, now);
      return;
    }
    case Step::kSetOutputConfiguration: {
      OutputConfiguration applied;
      const auto r = parse_output_configuration(m.payload, applied);
      if (!r.ok()) {
        emit(SessionEventKind::kConfigMismatch, "OutputConfiguration answer: " + describe(r));
      } else if (!(applied == config_.outputs)) {
        emit(SessionEventKind::kConfigMismatch,
             "device applied outputs " + outputs_text(applied) + ", asked for " + outputs_text(config_.outputs));
      }
      start_step(Step::kSetSyncSettings, now);
      return;
    }
    case Step::kSetSyncSettings: {
      const auto echoed = parse_sync_setting(m.payload);
      if (!echoed || !(*echoed == config_.sync)) {
        emit(SessionEventKind::kConfigMismatch,
             "SyncSettings answer of " + std::to_string(m.payload.size()) + " bytes differs from the request");
      }
      start_step(Step::kGoToMeasurement, now);
      return;
    }
    case Step::kGoToMeasurement:
      backoff_ = std::chrono::milliseconds(0);
      last_data_ = now;
      silent_reported_ = false;
      set_state(SessionState::kMeasuring, "GoToMeasurement acknowledged");
      return;
  }
}

void Mti3SessionMachine::start_step(Step step, TimePoint now) {
  step_ = step;
  attempt_ = 0;
  send_request(now);
}

void Mti3SessionMachine::send_request(TimePoint now) {
  std::size_t n = 0;
  if (step_ == Step::kSetOutputConfiguration) {
    n = encode_output_configuration(config_.outputs, tx_payload_);
  } else if (step_ == Step::kSetSyncSettings) {
    const auto s = encode_sync_setting(config_.sync);
    std::copy(s.begin(), s.end(), tx_payload_.begin());
    n = s.size();
  }
  send(request_mid(), std::span<const std::uint8_t>(tx_payload_.data(), n));
  ++attempt_;
  request_deadline_ = now + config_.ack_timeout;
}

void Mti3SessionMachine::send(std::uint8_t mid, std::span<const std::uint8_t> payload) {
  io::xbus_encode_append(output_, mid, payload);
}

void Mti3SessionMachine::on_timeout(TimePoint now) {
  ++stats_.command_timeouts;
  const std::string what = mid_text(request_mid());
  if (attempt_ < config_.attempts) {
    emit(SessionEventKind::kCommandTimeout,
         "no answer to " + what + " within " + std::to_string(config_.ack_timeout.count()) +
             " ms; sending again (attempt " + std::to_string(attempt_ + 1) + " of " + std::to_string(config_.attempts) +
             ")",
         request_mid());
    send_request(now);
    return;
  }
  fail_and_reopen(what + ": no answer after " + std::to_string(config_.attempts) + " attempts of " +
                      std::to_string(config_.ack_timeout.count()) + " ms",
                  now);
}

void Mti3SessionMachine::fail_and_reopen(const std::string& why, TimePoint now) {
  emit(SessionEventKind::kCommandFailed, why, request_mid());
  close(next_failure_backoff(), now);
  set_state(SessionState::kClosed, why + "; reopening in " + std::to_string(backoff_.count()) + " ms");
}

void Mti3SessionMachine::on_line_lost(const std::string& why, TimePoint now) {
  if (state_ == SessionState::kClosed) return;
  ++stats_.disconnects;
  emit(SessionEventKind::kDisconnected, why);
  close(config_.reopen_backoff_min, now);  // an unplug is not the device's fault: try again soon
  set_state(SessionState::kClosed, why);
}

void Mti3SessionMachine::close(std::chrono::milliseconds backoff, TimePoint now) {
  absorb_framer_counts();
  output_.clear();  // nothing more goes to a closed port
  backoff_ = backoff;
  reopen_at_ = now + backoff_;
}

void Mti3SessionMachine::handle_measurement_message(const io::XbusMessage& m, HostNs host_ns, TimePoint now) {
  if (m.mid == mid::kMtData2) {
    const Mtdata2Result r = parse_mtdata2(m.payload, values_);
    stats_.mtdata2.add(r);
    const ImuSampleResult s = imu_sample_from_mtdata2(values_, host_ns, sample_);
    if (s.ok()) {
      ++stats_.samples;
      if (callbacks_.on_sample) callbacks_.on_sample(sample_, values_);
    } else {
      ++stats_.incomplete_messages;
    }
    if (r.ok() && s.ok()) return;
    if (now < next_bad_message_report_) {
      ++bad_messages_unreported_;
      return;
    }
    std::string text = "MTData2 at stream byte " + std::to_string(m.stream_offset) + ": ";
    text += r.ok() ? std::string("parsed") : describe(r);
    if (s.missing != 0) text += "; lacks rig outputs (field mask " + hex8(s.missing) + ")";
    if (s.frame_not_enu) text += "; orientation/vectors not in ENU";
    if (bad_messages_unreported_ != 0) text += " (+" + std::to_string(bad_messages_unreported_) + " more)";
    bad_messages_unreported_ = 0;
    next_bad_message_report_ = now + std::chrono::seconds(1);
    emit(SessionEventKind::kBadMessage, text);
    return;
  }
  if (m.mid == mid::kError) {
    const DeviceError e = parse_device_error(m.payload);
    ++stats_.device_errors;
    emit(SessionEventKind::kDeviceError, describe(e) + " while measuring", 0, e.code);
    return;
  }
  if (m.mid == mid::kWakeUp) {
    // The device rebooted (brown-out, reset): it would start measuring with its stored
    // configuration; keep it in Config and apply ours again.
    set_state(SessionState::kConfiguring, "device rebooted (WakeUp) while measuring");
    handle_config_message(m, now);
  }
}

void Mti3SessionMachine::set_state(SessionState to, const std::string& why) {
  if (to == state_) return;
  SessionEvent e;
  e.kind = SessionEventKind::kStateChanged;
  e.from = state_;
  e.to = to;
  e.text = why;
  state_ = to;
  if (callbacks_.on_event) callbacks_.on_event(e);
}

void Mti3SessionMachine::emit(SessionEventKind kind, std::string text, std::uint8_t mid, std::uint8_t code) {
  if (!callbacks_.on_event) return;
  SessionEvent e;
  e.kind = kind;
  e.from = e.to = state_;
  e.mid = mid;
  e.error_code = code;
  e.text = std::move(text);
  callbacks_.on_event(e);
}

void Mti3SessionMachine::absorb_framer_counts() {
  stats_.framer_garbage_bytes += framer_.garbage_bytes() - framer_garbage_seen_;
  stats_.framer_bad_checksums += framer_.bad_checksums() - framer_bad_seen_;
  framer_garbage_seen_ = framer_.garbage_bytes();
  framer_bad_seen_ = framer_.bad_checksums();
}

}  // namespace armap::xsens
