// The time-server board's CAN traffic (rig.md "Time server on CAN"), with bus arbitration and
// frame durations so that receive times are as a real bus would give them.
#include "armap/sim/sensors/time_server_simulator.hpp"

#include <algorithm>
#include <queue>
#include <stdexcept>

#include "armap/io/byte_order.hpp"
#include "armap/sim/sensors/can_bit_timing.hpp"

namespace armap::sim {
namespace {

constexpr std::uint8_t kStatusGnssLocked = 1u << 0;
constexpr std::uint8_t kStatusLidarPpsOut = 1u << 2;
constexpr std::uint8_t kStatusCameraReady = 1u << 3;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

struct Pending {
  TstUs due_us = 0;
  std::uint64_t order = 0;  // creation order, the last tie-breaker
  CanWireFrame frame;
  int capture_index = -1;  // HOST_CAM_TRIGGER: which request
};

// Arbitration: lowest id first, then the one due first.
struct LosesArbitration {
  bool operator()(const Pending& a, const Pending& b) const {
    if (a.frame.id != b.frame.id) return a.frame.id > b.frame.id;
    if (a.due_us != b.due_us) return a.due_us > b.due_us;
    return a.order > b.order;
  }
};

std::uint64_t frame_key(std::uint16_t id, TstUs due_us) {
  return static_cast<std::uint64_t>(due_us) * 0x9E3779B97F4A7C15ULL + id;
}

}  // namespace

TimeServerOutput simulate_time_server(const TimeServerSimConfig& config, TstUs tst_begin_us, TstUs tst_end_us,
                                      const std::vector<CaptureRequest>& captures, std::uint64_t seed) {
  if (config.imu_pulse_hz <= 0 || kUsPerSecond % config.imu_pulse_hz != 0)
    throw std::invalid_argument("simulate_time_server: imu_pulse_hz must divide 1e6");
  const std::int64_t pulse_period_us = kUsPerSecond / config.imu_pulse_hz;
  TimeServerOutput out;
  std::vector<Pending> due;  // every frame known in advance, sorted by due time below
  std::uint64_t order = 0;
  auto add = [&](TstUs due_us, std::uint16_t id, std::uint8_t dlc, const std::uint8_t* data, bool host_to_ts,
                 int capture_index) {
    Pending p;
    p.due_us = due_us;
    p.order = order++;
    p.frame.id = id;
    p.frame.dlc = dlc;
    std::copy(data, data + dlc, p.frame.data.begin());
    p.frame.host_to_ts = host_to_ts;
    p.capture_index = capture_index;
    due.push_back(p);
  };

  // PPS and status at each whole second in the window.
  for (std::int64_t s = floor_div(tst_begin_us + kUsPerSecond - 1, kUsPerSecond); s * kUsPerSecond < tst_end_us; ++s) {
    const TstUs edge_us = s * kUsPerSecond;
    std::uint8_t pps[8];
    io::store_le64(pps, static_cast<std::uint64_t>(edge_us));
    add(edge_us, config.id_pps, 8, pps, false, -1);
    std::uint8_t status[8] = {};
    status[0] = kStatusGnssLocked | kStatusLidarPpsOut | kStatusCameraReady;
    status[1] = config.satellites;
    const auto uptime_s =
        config.uptime_at_start_s + static_cast<std::uint32_t>(floor_div(edge_us - tst_begin_us, kUsPerSecond));
    io::store_le32(status + 4, uptime_s);
    add(edge_us, config.id_status, 8, status, false, -1);
  }
  // IMU pulses on the PPS grid.
  std::uint32_t seq = config.pulse_seq_at_start;
  for (TstUs p = floor_div(tst_begin_us + pulse_period_us - 1, pulse_period_us) * pulse_period_us; p < tst_end_us;
       p += pulse_period_us, ++seq) {
    out.imu_pulse_tst_us.push_back(p);
    std::uint8_t data[8];
    io::store_le32(data, seq);
    io::store_le32(data + 4, static_cast<std::uint32_t>(p - floor_div(p, kUsPerSecond) * kUsPerSecond));
    add(p, config.id_imu_pulse, 8, data, false, -1);
  }
  // Camera triggers sent by the host.
  out.cam_fired_tst_us.assign(captures.size(), 0);
  std::vector<double> fire_delay_us(captures.size());
  for (std::size_t i = 0; i < captures.size(); ++i) {
    const CaptureRequest& c = captures[i];
    Random rng(seed ^ frame_key(c.capture_id, c.trigger_tst_us), "time-server-fire-delay");
    fire_delay_us[i] = rng.uniform(config.fire_delay_min_us, config.fire_delay_max_us);
    out.cam_fired_tst_us[i] = c.trigger_tst_us + seconds_to_tst(fire_delay_us[i] * 1e-6);
    if (c.trigger_tst_us < tst_begin_us || c.trigger_tst_us >= tst_end_us) continue;
    const std::uint8_t data[2] = {c.capture_id, c.lens_mask};
    add(c.trigger_tst_us, config.id_cam_trigger, 2, data, true, static_cast<int>(i));
  }
  std::stable_sort(due.begin(), due.end(), [](const Pending& a, const Pending& b) { return a.due_us < b.due_us; });

  // The bus: whenever it is free, the waiting frame that wins arbitration goes out.
  std::priority_queue<Pending, std::vector<Pending>, LosesArbitration> waiting;
  std::size_t next = 0;
  TstUs bus_free_us = tst_begin_us;
  while (next < due.size() || !waiting.empty()) {
    if (waiting.empty()) bus_free_us = std::max(bus_free_us, due[next].due_us);
    while (next < due.size() && due[next].due_us <= bus_free_us) waiting.push(due[next++]);
    Pending p = waiting.top();
    waiting.pop();
    const int bits = can_frame_bits(p.frame.id, p.frame.dlc, p.frame.data.data());
    bus_free_us += static_cast<TstUs>(bits) * kCanBitTimeUs;
    p.frame.tst_us = bus_free_us;
    if (!p.frame.host_to_ts) {
      Random rng(seed ^ frame_key(p.frame.id, p.due_us), "time-server-loss");
      p.frame.lost = rng.chance(config.frame_loss_probability);
      if (p.frame.lost) ++out.frames_lost;
    }
    out.frames.push_back(p.frame);
    if (p.capture_index >= 0) {
      // The time server has the trigger when the frame ends; the shutter fires after the delay
      // and TS_CAM_FIRED is due at once (it waits for the bus like any frame).
      const auto i = static_cast<std::size_t>(p.capture_index);
      const CaptureRequest& c = captures[i];
      const TstUs fire_us = p.frame.tst_us + seconds_to_tst(fire_delay_us[i] * 1e-6);
      out.cam_fired_tst_us[i] = fire_us;
      std::uint8_t data[8] = {};
      data[0] = c.capture_id;
      data[1] = c.lens_mask;
      io::store_le32(data + 4, static_cast<std::uint32_t>(fire_us - floor_div(fire_us, kUsPerSecond) * kUsPerSecond));
      Pending fired;
      fired.due_us = fire_us;
      fired.order = order++;
      fired.frame.id = config.id_cam_fired;
      fired.frame.dlc = 8;
      std::copy(data, data + 8, fired.frame.data.begin());
      // Insert into the due list keeping it sorted (a handful of captures per run).
      const auto pos = std::upper_bound(due.begin() + static_cast<std::ptrdiff_t>(next), due.end(), fired,
                                        [](const Pending& a, const Pending& b) { return a.due_us < b.due_us; });
      due.insert(pos, fired);
    }
  }
  return out;
}

}  // namespace armap::sim
