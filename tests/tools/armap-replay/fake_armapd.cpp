// fake_armapd: a stand-in for armapd, obeying exactly the contract armap-replay --with-daemon
// relies on, so the replayer's daemon machinery is tested before (and beside) the real daemon:
//   fake_armapd --rig FILE [--record DIR] [--pose-log FILE] [--log-level LEVEL]
//   - binds the rig's lidar ports on host_ip (net::UdpSource), opens the time server's UNIX CAN
//     transport at unix_address (peer unix_peer_address) and the IMU at imu.device
//     (xsens::Mti3Session, which configures the emulator), then sends READY=1 to NOTIFY_SOCKET;
//   - with --record, records everything it receives with bundle::BundleWriter into DIR (every
//     datagram as its Ethernet frame, every CAN frame both ways, the IMU's measurement bytes);
//   - SIGTERM: closes the bundle clean, sends STOPPING=1, exits 0.
// Test knobs, which armapd does not have: --drop-datagram N (leave the N-th lidar datagram out of
// the recording), --capture-after S (S s after the first TS_PPS, take one capture through the real
// camera::CaptureSequence on the rig's directory camera), --no-imu (never open the IMU),
// --die-before-ready (exit 4 at once), --exit-status N (exit N on SIGTERM).
#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "armap/bundle/bundle_writer.hpp"
#include "armap/camera/capture_sequence.hpp"
#include "armap/camera/directory_camera_backend.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/io/xbus_framer.hpp"
#include "armap/net/udp_source.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/timeserver/ts_codec.hpp"
#include "armap/timeserver/unix_can_transport.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/tool_cli.hpp"
#include "armap/xsens/mti3_session.hpp"
#include "armap/xsens/session_config.hpp"

namespace {

namespace fs = std::filesystem;
using namespace armap;
using SteadyClock = std::chrono::steady_clock;

struct Options {
  std::string rig, record, pose_log, log_level = "info";
  std::uint64_t drop_datagram = 0;
  double capture_after_s = -1;
  bool no_imu = false, die_before_ready = false;
  std::uint64_t exit_status = 0;
};

HostNs clock_ns(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

void notify(const std::string& state) {
  const char* where = std::getenv("NOTIFY_SOCKET");
  if (where == nullptr || *where == '\0') return;
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  const std::string path = where;
  std::memcpy(a.sun_path, path.data(), std::min(path.size(), sizeof a.sun_path - 1));
  if (path[0] == '@') a.sun_path[0] = '\0';
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path.size() + (path[0] == '@' ? 0 : 1));
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ::sendto(fd, state.data(), state.size(), 0, reinterpret_cast<const sockaddr*>(&a), len);
  ::close(fd);
}

void log(const Options& o, const std::string& line) {
  if (o.log_level != "quiet") std::fprintf(stderr, "fake_armapd: %s\n", line.c_str());
}

class FakeDaemon {
 public:
  FakeDaemon(const Options& o, const config::RigConfig& rig)
      : o_(o),
        rig_(rig),
        udp_(net::lidar_bindings(rig, net::BindAddress::kRigHostIp), udp_options()),
        can_(can_options(rig)),
        capture_config_(camera::capture_sequence_config(rig)) {
    if (!o.record.empty()) {
      bundle::BundleWriterOptions w;
      w.software_version = "fake_armapd (test)";
      w.rig_yaml = config::emit_rig_yaml(rig);
      w.rig_source = o.rig;
      writer_ = std::make_unique<bundle::BundleWriter>(o.record, w);
    }
    if (!o.no_imu) {
      xsens::Mti3SessionCallbacks cb;
      cb.on_raw = [this](std::span<const std::uint8_t> bytes, HostNs) { record_imu(bytes); };
      imu_ = std::make_unique<xsens::Mti3Session>(xsens::session_config_from_rig(rig.imu), cb);
    }
    if (rig.camera.backend == config::CameraBackendKind::kDirectory && o.capture_after_s >= 0) {
      backend_ = std::make_unique<camera::DirectoryCameraBackend>(rig.camera.directory);
      capture_ = std::make_unique<camera::CaptureSequence>(capture_config_, can_, *backend_, resolver_);
    }
  }

  // Until SIGTERM (signal_fd readable).
  void run(int signal_fd) {
    for (;;) {
      std::vector<pollfd> fds = {{signal_fd, POLLIN, 0}, {can_.poll_fd(), POLLIN, 0}};
      for (const int fd : udp_.fds()) fds.push_back({fd, POLLIN, 0});
      const int imu_fd = imu_ ? imu_->poll_fd() : -1;
      fds.push_back({imu_fd, POLLIN, 0});
      ::poll(fds.data(), fds.size(), 5);
      if ((fds[0].revents & POLLIN) != 0) {
        signalfd_siginfo info{};
        if (::read(signal_fd, &info, sizeof info) == sizeof info) {
          log(o_, std::string(::strsignal(static_cast<int>(info.ssi_signo))) + " from pid " + std::to_string(info.ssi_pid));
        }
        break;
      }
      drain_lidar();
      drain_can();
      if (imu_) imu_->on_poll(fds.back().revents, SteadyClock::now());
      run_capture();
    }
    // What the sockets and the pty still hold arrived before SIGTERM: record it too.
    drain_lidar();
    drain_can();
    if (imu_) imu_->on_poll(POLLIN, SteadyClock::now());
    if (writer_) writer_->close();
  }

 private:
  static net::UdpSourceOptions udp_options() {
    net::UdpSourceOptions u;
    u.warn = [](std::string_view w) { std::fprintf(stderr, "fake_armapd: %.*s\n", static_cast<int>(w.size()), w.data()); };
    return u;
  }
  static timeserver::UnixCanOptions can_options(const config::RigConfig& rig) {
    timeserver::UnixCanOptions c;
    c.local_address = rig.time_server.unix_address;
    c.peer_address = rig.time_server.unix_peer_address;
    c.interface_name = rig.time_server.can_interface;
    return c;
  }

  void drain_lidar() {
    while (udp_.next(batch_) > 0) {
      for (const net::Datagram& d : batch_) {
        if (++datagrams_ == o_.drop_datagram) continue;  // the knob: this one is "lost" by the recorder
        if (!writer_) continue;
        io::build_udp_frame_into(frame_, d.src, d.dst, d.payload(), ip_id_++);
        writer_->write_lidar_frame(d.host_ns, frame_);
      }
      batch_.clear();
    }
  }

  void drain_can() {
    std::array<timeserver::ReceivedCanFrame, 32> frames{};
    std::size_t n = 0;
    while ((n = can_.receive(frames)) > 0) {
      for (std::size_t i = 0; i < n; ++i) on_can(frames[i]);
    }
  }

  void on_can(const timeserver::ReceivedCanFrame& f) {
    if (writer_) writer_->write_can(timeserver::to_can_log_record(f.frame, f.host_ns, can_.interface_name()));
    const timeserver::TsDecodeResult r = timeserver::decode_ts_frame(f.frame, rig_.time_server.ids);
    if (!r.ok()) return;
    if (const auto* pps = std::get_if<timeserver::PpsEvent>(&r.message)) {
      resolver_.on_pps(*pps, f.host_ns);
      if (!first_pps_) first_pps_ = SteadyClock::now();
    } else if (const auto* pulse = std::get_if<timeserver::ImuPulseEvent>(&r.message)) {
      resolver_.on_imu_pulse(*pulse, f.host_ns);
    } else if (const auto* fired = std::get_if<timeserver::CamFiredEvent>(&r.message)) {
      if (capture_) capture_->on_cam_fired(*fired, f.host_ns, clock_ns(CLOCK_MONOTONIC));
    }
  }

  void record_imu(std::span<const std::uint8_t> bytes) {
    if (!writer_) return;
    framer_.push(bytes);
    io::XbusMessage m;
    std::uint64_t messages = 0;
    while (framer_.next(m)) ++messages;
    writer_->write_imu_bytes(bytes, messages);
  }

  void run_capture() {
    if (!capture_) return;
    const HostNs now = clock_ns(CLOCK_MONOTONIC);
    if (!requested_ && first_pps_ &&
        SteadyClock::now() - *first_pps_ >= std::chrono::duration<double>(o_.capture_after_s)) {
      requested_ = true;
      std::string why;
      const auto id = capture_->request(now, &why);
      log(o_, id ? "capture " + std::to_string(*id) + " triggered" : "capture refused: " + why);
      if (id && writer_) {
        timeserver::CamTriggerCommand t{static_cast<std::uint8_t>(*id & 0xFF), capture_config_.lens_mask};
        writer_->write_can(timeserver::to_can_log_record(timeserver::encode_ts_frame(t, rig_.time_server.ids),
                                                         clock_ns(CLOCK_REALTIME), can_.interface_name()));
      }
    }
    capture_->poll(now);
    if (auto result = capture_->take_result()) {
      log(o_, "capture " + std::to_string(result->event.capture_id) + ": " + to_string(result->event.status) +
                  (result->why.empty() ? "" : " (" + result->why + ")"));
      if (!writer_) return;
      for (std::size_t k = 0; k < result->lenses.size(); ++k) {
        const camera::LensResult& lens = result->lenses[k];
        if (!lens.ok) continue;
        const std::string rel = camera::lens_image_path(result->event.capture_id, static_cast<int>(k), lens.image.format);
        const fs::path path = fs::path(o_.record) / rel;
        fs::create_directories(path.parent_path());
        std::FILE* f = std::fopen(path.c_str(), "wb");
        if (f != nullptr) {
          std::fwrite(lens.image.bytes.data(), 1, lens.image.bytes.size(), f);
          std::fclose(f);
        }
        writer_->register_file(rel, 1);
      }
      writer_->write_capture(result->event);
    }
  }

  Options o_;
  config::RigConfig rig_;
  net::UdpSource udp_;
  timeserver::UnixCanTransport can_;
  std::unique_ptr<bundle::BundleWriter> writer_;
  std::unique_ptr<xsens::Mti3Session> imu_;
  timeserver::PpsOffsetResolver resolver_;
  camera::CaptureSequenceConfig capture_config_;
  std::unique_ptr<camera::DirectoryCameraBackend> backend_;
  std::unique_ptr<camera::CaptureSequence> capture_;
  std::optional<SteadyClock::time_point> first_pps_;
  bool requested_ = false;
  net::DatagramBatch batch_;
  std::vector<std::uint8_t> frame_;
  std::uint16_t ip_id_ = 0;
  std::uint64_t datagrams_ = 0;
  io::XbusFramer framer_;
};

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("fake_armapd", "armapd's command-line and notify contract, for armap-replay's tests.");
  CLI::App& app = cli.app();
  Options o;
  app.add_option("--rig", o.rig, "rig file")->required();
  app.add_option("--record", o.record, "record into this folder");
  app.add_option("--pose-log", o.pose_log, "accepted and ignored (no odometry here)");
  app.add_option("--log-level", o.log_level, "info | quiet");
  tools::add_uint_option(app, "--drop-datagram", o.drop_datagram, "leave the N-th lidar datagram out of the recording",
                         {1, 1'000'000'000, "a datagram number"});
  tools::add_real_option(app, "--capture-after", o.capture_after_s, "take one capture S s after the first TS_PPS",
                         {0.0, 3600.0, false, false, "seconds"});
  app.add_flag("--no-imu", o.no_imu, "never open the IMU");
  app.add_flag("--die-before-ready", o.die_before_ready, "exit 4 before READY=1");
  tools::add_uint_option(app, "--exit-status", o.exit_status, "exit with this status on SIGTERM", {0, 255, "an exit status"});
  return cli.run(argc, argv, [&] {
    if (o.die_before_ready) std::exit(4);
    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGINT);
    ::sigprocmask(SIG_BLOCK, &mask, nullptr);
    const int signal_fd = ::signalfd(-1, &mask, SFD_CLOEXEC);
    const config::RigConfig rig = config::load_rig_config(o.rig);
    FakeDaemon daemon(o, rig);
    notify("READY=1\nSTATUS=sensors configured\n");
    log(o, "ready");
    daemon.run(signal_fd);
    notify("STOPPING=1\n");
    log(o, "stopped");
    return static_cast<tools::ExitCode>(o.exit_status);
  });
}
