// Fuzz target: drivers/xsens parse_mtdata2 (and the ImuSample built from it), fed the way the
// daemon feeds it: Xbus stream -> XbusFramer -> every MTData2 (MID 0x36) payload.
//
// The first input byte picks the mode: even = the rest is one MTData2 payload as is (reaches deep
// packet layouts quickly); odd = the rest is a serial byte stream framed first (real captures as
// seeds, framer and parser together). Invariants besides "no crash, no sanitizer report":
//   - the parser reports a problem's offset inside the payload, names every status, and a clean
//     result has no skipped packets;
//   - only decoded fields are marked present;
//   - parsing is deterministic: the same payload twice gives the same result;
//   - a sample built from a message with every required field reports none missing.
#include <cstddef>
#include <cstdint>
#include <span>

#include "armap/xsens/imu_sample_from_mtdata2.hpp"
#include "armap/xsens/message_ids.hpp"
#include "armap/xsens/mtdata2_parser.hpp"
#include "armap/io/xbus_framer.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace armap::xsens;

void check_one(std::span<const std::uint8_t> payload) {
  Mtdata2Values values;
  const Mtdata2Result r = parse_mtdata2(payload, values);
  FUZZ_CHECK(r.offset <= payload.size());
  FUZZ_CHECK(!mtdata2_status_name(r.status).empty());
  FUZZ_CHECK(!describe(r).empty());
  if (r.ok()) FUZZ_CHECK(r.bad_packets == 0);
  constexpr std::uint32_t kKnown = (std::uint32_t{1} << static_cast<unsigned>(Field::kCount)) - 1;
  FUZZ_CHECK((values.present & ~kKnown) == 0);

  Mtdata2Values again;
  const Mtdata2Result r2 = parse_mtdata2(payload, again);
  FUZZ_CHECK(r2.status == r.status && r2.offset == r.offset && r2.packets == r.packets &&
             r2.unknown_packets == r.unknown_packets && r2.bad_packets == r.bad_packets);
  FUZZ_CHECK(again.present == values.present);

  Mtdata2Counters counters;
  counters.add(r);
  FUZZ_CHECK(counters.messages == 1);

  armap::ImuSample sample;
  const ImuSampleResult s = imu_sample_from_mtdata2(values, 0, sample);
  if ((values.present & kRigImuFields) == kRigImuFields) FUZZ_CHECK(s.missing == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::span<const std::uint8_t> rest(data + 1, size - 1);
  if ((data[0] & 1) == 0) {
    check_one(rest);
    return 0;
  }
  armap::io::XbusFramer framer;
  armap::io::XbusMessage msg;
  framer.push(rest);
  framer.finish();
  while (framer.next(msg)) {
    if (msg.mid == mid::kMtData2) check_one(msg.payload);
  }
  return 0;
}
