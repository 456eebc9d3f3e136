// imu.xbus: the raw serial bytes of the MTi-3 in measurement state. Garbage may stay in (it is
// what the line produced) and is reported, not rejected; every MTData2 must carry the
// PacketCounter and SampleTimeFine that time-stamping depends on.
#include <exception>
#include <map>
#include <optional>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/xbus_stream.hpp"
#include "check_context.hpp"

namespace armap::bundle::check {
namespace {

constexpr std::uint8_t kMidMtData2 = 0x36;
constexpr std::uint8_t kMidError = 0x42;

// Data ids present in an MTData2 payload; false if the packet chain does not add up.
bool data_ids(const std::vector<std::uint8_t>& payload, std::map<std::uint16_t, std::uint16_t>& ids_out,
              std::uint16_t& counter) {
  std::size_t pos = 0;
  bool have_counter = false;
  while (pos + 3 <= payload.size()) {
    const std::uint16_t id = io::load_be16(payload.data() + pos);
    const std::size_t size = payload[pos + 2];
    if (pos + 3 + size > payload.size()) return false;
    ids_out[id] = static_cast<std::uint16_t>(size);
    if (id == 0x1020 && size == 2) {
      counter = io::load_be16(payload.data() + pos + 3);
      have_counter = true;
    }
    pos += 3 + size;
  }
  return pos == payload.size() && have_counter;
}

}  // namespace

void check_imu_stream(CheckContext& ctx) {
  StreamCount& count = ctx.streams[kImuXbus];
  count.record_name = "message";
  std::map<std::uint8_t, std::uint64_t> per_mid;
  std::uint64_t mtdata2 = 0, missing_fields = 0, counter_gaps = 0, counter_repeats = 0, counter_backwards = 0,
                errors_from_device = 0;
  bool have_counter = false;
  std::uint16_t last_counter = 0;
  std::uint64_t bad_checksums = 0, garbage = 0;
  std::optional<io::XbusFileReader> opened;
  try {
    io::XbusFileReader& reader = opened.emplace(ctx.path(kImuXbus));
    io::XbusMessage m;
    while (reader.next(m)) {
      ++per_mid[m.mid];
      if (m.mid == kMidError) ++errors_from_device;
      if (m.mid != kMidMtData2) continue;
      ++mtdata2;
      std::map<std::uint16_t, std::uint16_t> ids;
      std::uint16_t counter = 0;
      if (!data_ids(m.payload, ids, counter) || !ids.count(0x1060)) {
        ++missing_fields;
        continue;
      }
      // PacketCounter counts +1 per message sent; a repeat or a step back is no gap (it would read
      // as a wrap of 65535 otherwise) but breaks the pairing with the pulses.
      const CounterStep step = counter_step(last_counter, counter, 16);
      if (have_counter) {
        counter_gaps += step.missing;
        counter_repeats += step.repeated ? 1 : 0;
        counter_backwards += step.backwards ? 1 : 0;
      }
      have_counter = true;
      if (!step.repeated) last_counter = counter;
    }
    count.tail = reader.tail();
    bad_checksums = reader.bad_checksums();
    garbage = reader.garbage_bytes();
  } catch (const std::exception& e) {
    ctx.report.error("imu-parse", e.what());
  }
  if (opened) count.records = opened->records();
  ctx.imu_messages = mtdata2;
  ctx.report.figure("imu MTData2 messages", fmt_count(mtdata2));
  ctx.report.figure("imu bad checksums", fmt_count(bad_checksums));
  ctx.report.figure("imu garbage bytes", fmt_count(garbage));
  if (mtdata2 == 0) ctx.report.error("imu-empty", "imu.xbus holds no MTData2 message");
  if (missing_fields > 0) {
    ctx.report.error(
        "imu-fields",
        fmt_count(missing_fields) +
            " MTData2 messages lack PacketCounter (0x1020) or SampleTimeFine (0x1060), or their packets do not add up");
  }
  if (counter_gaps > 0)
    ctx.report.warning("imu-gaps", fmt_count(counter_gaps) + " MTData2 PacketCounter values skipped");
  if (counter_repeats + counter_backwards > 0) {
    ctx.report.error("imu-counter", fmt_count(counter_repeats) + " MTData2 PacketCounter values repeat and " +
                                        fmt_count(counter_backwards) +
                                        " go back (the MTi-3 counts +1 per message; the pairing with the pulses breaks)");
  }
  if (errors_from_device > 0)
    ctx.report.warning("imu-error", fmt_count(errors_from_device) + " Error (0x42) messages from the device");
  // SendLatest: one message per pulse. A message lost on the line (bad checksum) still answered
  // a pulse; its PacketCounter gap counts it (the bad-checksum count also holds false preambles).
  if (ctx.imu_pulse_span > 0 && mtdata2 > 0) {
    const std::uint64_t answered = mtdata2 + counter_gaps;
    const double ratio = static_cast<double>(answered) / static_cast<double>(ctx.imu_pulse_span);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%llu messages for %llu pulses (%.3f)", static_cast<unsigned long long>(answered),
                  static_cast<unsigned long long>(ctx.imu_pulse_span), ratio);
    ctx.report.figure("imu per pulse", buf);
    if (ratio < 0.99 || ratio > 1.01) {
      ctx.report.warning("imu-pulses", std::string("IMU messages and time-server pulses disagree: ") + buf);
    }
  }
}

}  // namespace armap::bundle::check
