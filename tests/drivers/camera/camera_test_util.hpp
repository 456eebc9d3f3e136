// Helpers for the camera tests: a scratch bundle directory with lens images, and a fake time-server
// board on the UNIX CAN transport that answers HOST_CAM_TRIGGER the way a test asks it to.
#pragma once

#include <stdlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/timeserver/ts_codec.hpp"
#include "armap/timeserver/unix_can_transport.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::camera::test {

struct TempDir : ::armap::test::ScratchDir {
  TempDir() : ScratchDir("armap-cam") {}
};

using ::armap::test::write_file;

// Bytes that pass for a JPEG by their first bytes (SOI, APP0) and differ per capture and lens.
inline std::vector<std::uint8_t> fake_jpeg(std::uint32_t capture_id, int lens, std::size_t size = 4096) {
  std::vector<std::uint8_t> b(size);
  for (std::size_t i = 0; i < size; ++i) b[i] = static_cast<std::uint8_t>(i * 31 + capture_id * 7 + lens);
  b[0] = 0xFF, b[1] = 0xD8, b[2] = 0xFF, b[3] = 0xE0;
  b[size - 2] = 0xFF, b[size - 1] = 0xD9;
  return b;
}

// The board's side of the bus: sends PPS when told, and answers each trigger per `mode`.
class FakeTimeServer {
 public:
  enum class Mode { kAnswer, kSilent, kDropLens2, kWrongId };

  FakeTimeServer(const std::string& local, const std::string& peer) : transport_({local, peer, "can0", 0}) {}

  void send(const timeserver::TsMessage& m) {
    if (transport_.send(timeserver::encode_ts_frame(m, ids_)) != timeserver::CanSendStatus::kSent) {
      throw std::runtime_error("fake time server: send failed");
    }
  }

  // Reads what the host sent; answers triggers. Returns the triggers seen in this call.
  std::vector<timeserver::CamTriggerCommand> serve(Mode mode, std::uint32_t us_since_pps) {
    std::vector<timeserver::CamTriggerCommand> triggers;
    timeserver::ReceivedCanFrame in[8];
    for (std::size_t n; (n = transport_.receive(in)) > 0;) {
      for (std::size_t i = 0; i < n; ++i) {
        const auto d = timeserver::decode_ts_frame(in[i].frame, ids_);
        const auto* t = d.ok() ? std::get_if<timeserver::CamTriggerCommand>(&d.message) : nullptr;
        if (t == nullptr) continue;
        triggers.push_back(*t);
        raw_triggers.push_back(in[i].frame);
        timeserver::CamFiredEvent fired{t->capture_id, t->lens_mask, us_since_pps};
        if (mode == Mode::kSilent) continue;
        if (mode == Mode::kDropLens2) fired.lens_mask = static_cast<std::uint8_t>(fired.lens_mask & ~0x04);
        if (mode == Mode::kWrongId) fired.capture_id = static_cast<std::uint8_t>(fired.capture_id + 1);
        send(fired);
      }
    }
    return triggers;
  }

  std::vector<struct can_frame> raw_triggers;

 private:
  timeserver::TsIds ids_;
  timeserver::UnixCanTransport transport_;
};

}  // namespace armap::camera::test
