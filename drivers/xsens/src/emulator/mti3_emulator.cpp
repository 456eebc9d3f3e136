#include "armap/xsens/emulator/mti3_emulator.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <numbers>
#include <system_error>

#include "armap/xsens/device_error.hpp"
#include "armap/xsens/emulator/mtdata2_writer.hpp"
#include "armap/xsens/message_ids.hpp"
#include "armap/xsens/status_word.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/xbus_message.hpp"

namespace armap::xsens::emulator {

namespace {
std::size_t frame_bytes(const io::XbusMessage& m) { return m.payload.size() + (m.payload.size() >= 255 ? 7 : 5); }

// Factory output: quaternion and packet counter at 100 Hz (sensors.md §2.1, mtidocs "miscellaneous").
OutputConfiguration factory_outputs() {
  OutputConfiguration c;
  c.entries[c.count++] = {data_type::kPacketCounter, kRateEveryMessage};
  c.entries[c.count++] = {data_type::kQuaternion, 100};
  return c;
}
}  // namespace

Mti3Emulator::Mti3Emulator(Mti3EmulatorOptions options)
    : options_(std::move(options)), clock_origin_(Clock::now()), applied_(factory_outputs()), rng_(options_.seed) {
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
  {
    std::lock_guard lock(mutex_);
    plug_in();
  }
  thread_ = std::thread([this] { run(); });
}

Mti3Emulator::~Mti3Emulator() {
  {
    std::lock_guard lock(mutex_);
    ops_.push_back(Op::kStop);
  }
  wake_eventfd();
  thread_.join();
  pty_.reset();
  ::close(wake_fd_);
}

void Mti3Emulator::wake_eventfd() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void Mti3Emulator::set_stream(std::vector<std::uint8_t> xbus) {
  // Cut after each message, so every chunk is "whatever came before + one message".
  std::vector<std::vector<std::uint8_t>> chunks;
  io::XbusFramer framer;
  framer.push(xbus);
  framer.finish();
  io::XbusMessage m;
  std::size_t begin = 0;
  while (framer.next(m)) {
    const std::size_t end = static_cast<std::size_t>(m.stream_offset) + frame_bytes(m);
    chunks.emplace_back(xbus.begin() + static_cast<std::ptrdiff_t>(begin),
                        xbus.begin() + static_cast<std::ptrdiff_t>(end));
    begin = end;
  }
  if (begin < xbus.size()) {
    if (chunks.empty()) chunks.emplace_back();
    chunks.back().insert(chunks.back().end(), xbus.begin() + static_cast<std::ptrdiff_t>(begin), xbus.end());
  }
  std::lock_guard lock(mutex_);
  stream_chunks_ = std::move(chunks);
  next_chunk_ = 0;
}

void Mti3Emulator::pulse() {
  {
    std::lock_guard lock(mutex_);
    ++pulses_requested_;
  }
  wake_eventfd();
}

void Mti3Emulator::schedule_pulses(std::vector<Clock::time_point> times) {
  {
    std::lock_guard lock(mutex_);
    schedule_.insert(schedule_.end(), times.begin(), times.end());
  }
  wake_eventfd();
}

void Mti3Emulator::unplug() { do_op(Op::kUnplug); }
void Mti3Emulator::replug() { do_op(Op::kReplug); }
void Mti3Emulator::reboot() { do_op(Op::kReboot); }
void Mti3Emulator::inject(std::vector<std::uint8_t> bytes) {
  {
    std::lock_guard lock(mutex_);
    injections_.push_back(std::move(bytes));
  }
  do_op(Op::kInject);
}
void Mti3Emulator::corrupt_next_checksums(std::uint64_t count) {
  std::lock_guard lock(mutex_);
  corrupt_checksums_ += count;
}
void Mti3Emulator::set_muted(bool muted) {
  std::lock_guard lock(mutex_);
  muted_ = muted;
}
std::vector<MeasurementWrite> Mti3Emulator::measurement_log() const {
  std::lock_guard lock(mutex_);
  return measurement_log_;
}
std::uint64_t Mti3Emulator::messages_muted() const {
  std::lock_guard lock(mutex_);
  return messages_muted_;
}

void Mti3Emulator::do_op(Op op) {
  std::unique_lock lock(mutex_);
  ops_.push_back(op);
  const std::uint64_t ticket = ++ops_queued_;
  wake_eventfd();
  op_done_.wait(lock, [&] { return ops_done_ >= ticket; });
}

EmulatorState Mti3Emulator::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}
std::string Mti3Emulator::slave_path() const {
  std::lock_guard lock(mutex_);
  return pty_ ? pty_->slave_path() : std::string();
}
OutputConfiguration Mti3Emulator::applied_outputs() const {
  std::lock_guard lock(mutex_);
  return applied_;
}
std::vector<SyncSetting> Mti3Emulator::sync_settings() const {
  std::lock_guard lock(mutex_);
  return sync_;
}
std::uint64_t Mti3Emulator::requests(std::uint8_t mid) const {
  std::lock_guard lock(mutex_);
  const auto it = requests_.find(mid);
  return it == requests_.end() ? 0 : it->second;
}
std::uint64_t Mti3Emulator::messages_sent() const {
  std::lock_guard lock(mutex_);
  return messages_sent_;
}
std::size_t Mti3Emulator::stream_messages_left() const {
  std::lock_guard lock(mutex_);
  return stream_chunks_.size() - next_chunk_;
}
std::vector<std::uint8_t> Mti3Emulator::measurement_bytes() const {
  std::lock_guard lock(mutex_);
  return measurement_bytes_;
}

bool Mti3Emulator::wait_for(const std::function<bool(const Mti3Emulator&)>& pred,
                            std::chrono::milliseconds timeout) const {
  const auto deadline = Clock::now() + timeout;
  while (!pred(*this)) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

void Mti3Emulator::plug_in() {
  pty_ = std::make_unique<PseudoTerminal>(options_.link_path);
  framer_ = io::XbusFramer();
  // Power-up: WakeUp, then measurement with the stored configuration unless WakeUpAck comes.
  state_ = EmulatorState::kWaking;
  wake_deadline_ = Clock::now() + options_.wake_up_window;
  if (options_.answers && !muted_) {
    const auto wake = io::xbus_encode(mid::kWakeUp, {});
    write_bytes(wake, false);
  }
}

void Mti3Emulator::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    while (!ops_.empty()) {
      const Op op = ops_.front();
      ops_.pop_front();
      if (op == Op::kStop) return;
      if (op == Op::kUnplug || op == Op::kReplug) {
        pty_.reset();
        state_ = EmulatorState::kUnplugged;
      }
      if (op == Op::kReplug) {
        ++plugs_;
        plug_in();
      }
      if (op == Op::kInject && !injections_.empty()) {
        const std::vector<std::uint8_t> noise = std::move(injections_.front());
        injections_.pop_front();
        if (!muted_) write_bytes(noise, state_ == EmulatorState::kMeasurement);
      }
      if (op == Op::kReboot && pty_) {
        state_ = EmulatorState::kWaking;
        wake_deadline_ = Clock::now() + options_.wake_up_window;
        if (options_.answers && !muted_) write_bytes(io::xbus_encode(mid::kWakeUp, {}), state_ == EmulatorState::kMeasurement);
      }
      ++ops_done_;
      op_done_.notify_all();
    }
    for (; pulses_requested_ > 0; --pulses_requested_) send_pulse();
    const auto now = Clock::now();
    run_timers(now);

    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_timer() - now);
    const int timeout_ms = static_cast<int>(std::clamp<std::int64_t>(wait.count() + 1, 0, 50));
    pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {pty_ ? pty_->master_fd() : -1, POLLIN, 0}};
    lock.unlock();
    ::poll(fds, 2, timeout_ms);
    lock.lock();
    if ((fds[0].revents & POLLIN) != 0) {
      std::uint64_t v = 0;
      [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &v, sizeof v);
    }
    if (pty_ && (fds[1].revents & POLLIN) != 0) handle_input();
  }
}

Mti3Emulator::Clock::time_point Mti3Emulator::next_timer() const {
  auto t = Clock::now() + std::chrono::milliseconds(50);
  if (state_ == EmulatorState::kWaking) t = std::min(t, wake_deadline_);
  if (!schedule_.empty()) t = std::min(t, schedule_.front());
  if (state_ == EmulatorState::kMeasurement && options_.generate_hz > 0 && stream_chunks_.empty()) {
    t = std::min(t, next_generated_);
  }
  return t;
}

void Mti3Emulator::run_timers(Clock::time_point now) {
  if (state_ == EmulatorState::kWaking && now >= wake_deadline_) {
    state_ = EmulatorState::kMeasurement;  // nobody answered WakeUp: measure with what is stored
    measurement_requested_ = false;
    measurement_bytes_.clear();
    next_generated_ = now;
  }
  while (!schedule_.empty() && schedule_.front() <= now) {
    schedule_.pop_front();
    send_pulse();
  }
  if (state_ == EmulatorState::kMeasurement && options_.generate_hz > 0 && stream_chunks_.empty() &&
      now >= next_generated_) {
    send_generated();
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.generate_hz));
    next_generated_ += period;
    if (next_generated_ < now) next_generated_ = now + period;  // fell behind: do not burst
  }
}

void Mti3Emulator::handle_input() {
  std::uint8_t buf[1024];
  for (;;) {
    const ssize_t n = ::read(pty_->master_fd(), buf, sizeof buf);
    if (n <= 0) break;
    framer_.push(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(n)));
  }
  io::XbusMessage m;
  while (framer_.next(m)) handle_request(m);
}

void Mti3Emulator::handle_request(const io::XbusMessage& m) {
  ++requests_[m.mid];
  if (!options_.answers || muted_) return;
  if (options_.error_for_mid && *options_.error_for_mid == m.mid) {
    reply_error(options_.error_code);
    return;
  }
  if (m.mid == mid::kWakeUpAck) {
    if (state_ == EmulatorState::kWaking) state_ = EmulatorState::kConfig;
    return;
  }
  if (m.mid == mid::kGoToConfig) {
    state_ = EmulatorState::kConfig;
    reply(mid::kGoToConfigAck, {});
    return;
  }
  if (m.mid == mid::kReset) {
    reply(mid::kResetAck, {});
    state_ = EmulatorState::kWaking;
    wake_deadline_ = Clock::now() + options_.wake_up_window;
    write_bytes(io::xbus_encode(mid::kWakeUp, {}), false);
    return;
  }
  if (state_ == EmulatorState::kMeasurement) {
    // Emulator's choice: configuration requests are refused while measuring.
    reply_error(error_code::kInvalidMessage);
    return;
  }
  if (state_ == EmulatorState::kWaking) state_ = EmulatorState::kConfig;
  switch (m.mid) {
    case mid::kReqDid: {
      std::uint8_t id[4];
      io::store_be32(id, options_.device_id);
      reply(mid::kDeviceId, id);
      return;
    }
    case mid::kReqFirmwareRevision: {
      std::uint8_t fw[11] = {options_.firmware[0], options_.firmware[1], options_.firmware[2]};
      io::store_be32(fw + 3, options_.firmware_build);
      io::store_be32(fw + 7, options_.firmware_svn);
      reply(mid::kFirmwareRevision, fw);
      return;
    }
    case mid::kSetOutputConfiguration: {
      OutputConfiguration requested;
      if (!m.payload.empty()) {
        if (!parse_output_configuration(m.payload, requested).ok()) {
          reply_error(error_code::kInvalidParameter);
          return;
        }
        for (const auto& e : requested.view()) {
          if (!mti3_supports(e.data_id)) {
            reply_error(error_code::kInvalidParameter);
            return;
          }
        }
        applied_ = requested;
      }
      std::uint8_t out[4 * kMaxOutputEntries];
      const std::size_t n = encode_output_configuration(applied_, out);
      reply(mid::kOutputConfiguration, std::span<const std::uint8_t>(out, n));
      return;
    }
    case mid::kSetSyncSettings: {
      if (m.payload.empty() || m.payload.size() % kSyncSettingBytes != 0) {
        reply_error(error_code::kInvalidParameter);
        return;
      }
      std::vector<SyncSetting> settings;
      for (std::size_t off = 0; off < m.payload.size(); off += kSyncSettingBytes) {
        const auto s = parse_sync_setting(std::span(m.payload).subspan(off, kSyncSettingBytes));
        // MTi 1-series: SendLatest on In1 or ReqData only (XSP supportedSyncSettingsForMtiXDevice).
        if (!s || s->function != sync_function::kSendLatest ||
            (s->line != sync_line::kIn1 && s->line != sync_line::kReqData)) {
          reply_error(error_code::kInvalidParameter);
          return;
        }
        settings.push_back(*s);
      }
      sync_ = settings;
      reply(mid::kSyncSettings, m.payload);
      return;
    }
    case mid::kGoToMeasurement:
      reply(mid::kGoToMeasurementAck, {});
      state_ = EmulatorState::kMeasurement;
      measurement_requested_ = true;
      measurement_bytes_.clear();
      next_generated_ = Clock::now();
      return;
    default:
      reply_error(error_code::kInvalidMessage);
      return;
  }
}

void Mti3Emulator::add_garbage(std::vector<std::uint8_t>& out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(rng_()));
}

void Mti3Emulator::reply(std::uint8_t reply_mid, std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> bytes;
  add_garbage(bytes, options_.garbage_before_answers);
  io::xbus_encode_append(bytes, reply_mid, payload);
  write_bytes(bytes, false);
}

void Mti3Emulator::reply_error(std::uint8_t code) {
  const std::uint8_t payload[1] = {code};
  reply(mid::kError, payload);
}

void Mti3Emulator::send_pulse() {
  if (state_ != EmulatorState::kMeasurement) {
    // SendLatest only answers in measurement. A device unplugged, rebooting or being configured
    // again after the stream began still lives in the present: that instant's sample never
    // exists, so the recorded stream moves on with the pulses instead of coming back stale.
    if (stream_begun_ && next_chunk_ < stream_chunks_.size()) {
      ++next_chunk_;
      ++messages_muted_;
    }
    return;
  }
  if (stream_chunks_.empty()) {
    send_generated();
    return;
  }
  if (next_chunk_ >= stream_chunks_.size()) return;
  if (muted_) {
    ++next_chunk_;  // the device is dead to the world: this pulse's message never exists
    ++messages_muted_;
    return;
  }
  stream_begun_ = true;
  if (corrupt_checksums_ > 0 && !stream_chunks_[next_chunk_].empty()) {
    --corrupt_checksums_;
    std::vector<std::uint8_t> bad = stream_chunks_[next_chunk_++];
    bad.back() = static_cast<std::uint8_t>(bad.back() + 1);  // Xbus: the last byte is the checksum
    write_bytes(bad, true);
  } else {
    write_bytes(stream_chunks_[next_chunk_++], true);
  }
  ++messages_sent_;
}

void Mti3Emulator::send_generated() {
  // A slow yaw turn at rest, on the emulator's own 10 kHz clock (rig.md: SampleTimeFine ticks).
  const double t_s = std::chrono::duration<double>(Clock::now() - clock_origin_).count();
  Mtdata2Values& v = generated_;
  ++v.packet_counter;
  v.sample_time_fine = static_cast<std::uint32_t>(static_cast<std::uint64_t>(t_s * 10000.0) + 5'000'000);
  v.sample_time_coarse_s = v.sample_time_fine / 10000;
  const double yaw_rate_rad_s = 0.1;
  const double yaw = yaw_rate_rad_s * t_s;
  v.quaternion.value = {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
  v.euler_angles_deg.value = {0.0, 0.0, std::remainder(yaw, 2 * std::numbers::pi) * 180.0 / std::numbers::pi};
  v.rate_of_turn_rad_s.value = {0.001, -0.002, yaw_rate_rad_s};
  v.acceleration_m_s2.value = {0.05, -0.02, 9.81};
  v.free_acceleration_m_s2.value = {0.05, -0.02, 0.0};
  v.delta_v_m_s.value = {0.0005, -0.0002, 0.0981};
  v.delta_q.value = {std::cos(yaw_rate_rad_s * 0.005), 0.0, 0.0, std::sin(yaw_rate_rad_s * 0.005)};
  v.magnetic_field_au.value = {0.3, 0.1, -0.5};
  v.temperature_c.value = {36.8125};
  v.baro_pressure_pa = 101325;
  v.status_word = status_bit::kSelfTestOk | status_bit::kOrientationValid | status_bit::kSyncInMarker;
  v.status_byte = static_cast<std::uint8_t>(v.status_word);
  std::vector<std::uint8_t> payload;
  write_mtdata2(applied_, v, payload);
  std::vector<std::uint8_t> bytes;
  add_garbage(bytes, options_.garbage_between_messages);
  io::xbus_encode_append(bytes, mid::kMtData2, payload);
  write_bytes(bytes, true);
  ++messages_sent_;
}

void Mti3Emulator::write_bytes(std::span<const std::uint8_t> bytes, bool measurement) {
  if (!pty_) return;
  std::size_t done = 0;
  const auto give_up = Clock::now() + options_.full_wait;
  while (done < bytes.size()) {
    const ssize_t n = ::write(pty_->master_fd(), bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && Clock::now() < give_up) {
      pollfd pfd{pty_->master_fd(), POLLOUT, 0};
      ::poll(&pfd, 1, 10);  // wait for the reader, then try again
    } else {
      break;  // full (nobody reading): a UART drops what no one takes
    }
  }
  if (measurement) {
    measurement_bytes_.insert(measurement_bytes_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(done));
    if (done > 0) {
      measurement_log_.push_back({std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(done)),
                                  Clock::now(), plugs_, measurement_requested_});
    }
  }
}

}  // namespace armap::xsens::emulator
