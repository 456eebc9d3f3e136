// The daemon's side of a replay, in the test's own process: the rig's UDP sockets, the time
// server's UNIX CAN transport and an Mti3Session on the IMU pty, read on one thread, keeping what
// arrived (for the test's own oracle) and recording it with BundleWriter (for the recording
// check). It can send one HOST_CAM_TRIGGER and notes what the answer found staged.
#pragma once

#include <poll.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <thread>
#include <variant>
#include <vector>

#include "armap/bundle/bundle_writer.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/net/udp_source.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/timeserver/ts_codec.hpp"
#include "armap/timeserver/unix_can_transport.hpp"
#include "armap/xsens/mti3_session.hpp"
#include "armap/xsens/session_config.hpp"

namespace armap::replay::test {

struct ReceivedFired {
  timeserver::CamFiredEvent fired;
  HostNs host_ns = 0;           // kernel receive stamps (CLOCK_REALTIME) of the answer ...
  HostNs last_pps_host_ns = 0;  // ... and of the TS_PPS before it
  bool images_were_staged = false;  // every lens file existed when it arrived
};

class DaemonStandIn {
 public:
  // trigger_after_pps: send one HOST_CAM_TRIGGER {id, 0x0F} after this many TS_PPS (0: never).
  DaemonStandIn(const config::RigConfig& rig, const std::string& record_dir, int trigger_after_pps = 0,
                std::uint8_t trigger_id = 1)
      : rig_(rig), trigger_after_pps_(trigger_after_pps), trigger_id_(trigger_id) {
    bundle::BundleWriterOptions w;
    w.software_version = "daemon stand-in (test)";
    w.rig_yaml = config::emit_rig_yaml(rig);
    writer_ = std::make_unique<bundle::BundleWriter>(record_dir, w);
    udp_ = std::make_unique<net::UdpSource>(net::lidar_bindings(rig, net::BindAddress::kRigHostIp));
    timeserver::UnixCanOptions c;
    c.local_address = rig.time_server.unix_address;
    c.peer_address = rig.time_server.unix_peer_address;
    can_ = std::make_unique<timeserver::UnixCanTransport>(c);
    xsens::Mti3SessionCallbacks cb;
    cb.on_raw = [this](std::span<const std::uint8_t> b, HostNs) {
      imu_bytes.insert(imu_bytes.end(), b.begin(), b.end());
      writer_->write_imu_bytes(b, 0);
    };
    imu_ = std::make_unique<xsens::Mti3Session>(xsens::session_config_from_rig(rig.imu), cb);
    thread_ = std::thread([this] { run(); });
  }
  ~DaemonStandIn() { stop(); }

  // Stops the thread and closes the recording; what arrived is complete afterwards.
  void stop() {
    if (!thread_.joinable()) return;
    stop_ = true;
    thread_.join();
    writer_->close();
  }

  std::map<std::uint16_t, std::vector<std::vector<std::uint8_t>>> payloads;  // by binding, arrival order
  std::map<std::uint16_t, std::vector<io::UdpEndpoint>> senders;            // by binding
  std::vector<struct can_frame> can_frames;                                 // ts->host, arrival order
  std::vector<std::uint8_t> imu_bytes;
  std::optional<ReceivedFired> fired;
  std::string staging_dir;  // where a trigger's images must be when its answer arrives

  const net::UdpSource& udp() const { return *udp_; }

 private:
  void run() {
    net::DatagramBatch batch;
    std::vector<std::uint8_t> frame;
    std::uint16_t ip_id = 0;
    std::array<timeserver::ReceivedCanFrame, 32> frames{};
    int pps = 0;
    HostNs last_pps = 0;
    while (!stop_) {
      std::vector<pollfd> fds = {{can_->poll_fd(), POLLIN, 0}, {imu_->poll_fd(), POLLIN, 0}};
      for (const int fd : udp_->fds()) fds.push_back({fd, POLLIN, 0});
      ::poll(fds.data(), fds.size(), 2);
      while (udp_->next(batch) > 0) {
        for (const net::Datagram& d : batch) {
          payloads[d.binding].emplace_back(d.payload().begin(), d.payload().end());
          senders[d.binding].push_back(d.src);
          io::build_udp_frame_into(frame, d.src, d.dst, d.payload(), ip_id++);
          writer_->write_lidar_frame(d.host_ns, frame);
        }
        batch.clear();
      }
      std::size_t n = 0;
      while ((n = can_->receive(frames)) > 0) {
        for (std::size_t i = 0; i < n; ++i) {
          const auto& f = frames[i];
          can_frames.push_back(f.frame);
          writer_->write_can(timeserver::to_can_log_record(f.frame, f.host_ns, "can0"));
          const timeserver::TsDecodeResult r = timeserver::decode_ts_frame(f.frame, rig_.time_server.ids);
          if (!r.ok()) continue;
          if (std::holds_alternative<timeserver::PpsEvent>(r.message)) {
            last_pps = f.host_ns;
            if (++pps == trigger_after_pps_) send_trigger();
          }
          // After the trigger only: the bundle's own TS_CAM_FIRED frames are replayed too.
          const auto* c = std::get_if<timeserver::CamFiredEvent>(&r.message);
          if (c != nullptr && triggered_ && c->capture_id == trigger_id_) {
            ReceivedFired got{*c, f.host_ns, last_pps, images_present()};
            if (!fired) fired = got;
          }
        }
      }
      imu_->on_poll(fds[1].revents, std::chrono::steady_clock::now());
    }
  }

  void send_trigger() {
    const auto frame = timeserver::encode_ts_frame(timeserver::CamTriggerCommand{trigger_id_, 0x0F}, rig_.time_server.ids);
    while (can_->send(frame) != timeserver::CanSendStatus::kSent) std::this_thread::yield();
    triggered_ = true;
  }

  bool images_present() const {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(staging_dir) / "camera" / std::to_string(trigger_id_);
    for (int k = 0; k < 4; ++k) {
      if (!fs::is_regular_file(dir / ("lens" + std::to_string(k) + ".jpg"))) return false;
    }
    return true;
  }

  config::RigConfig rig_;
  int trigger_after_pps_;
  std::uint8_t trigger_id_;
  std::unique_ptr<bundle::BundleWriter> writer_;
  std::unique_ptr<net::UdpSource> udp_;
  std::unique_ptr<timeserver::UnixCanTransport> can_;
  std::unique_ptr<xsens::Mti3Session> imu_;
  bool triggered_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace armap::replay::test
