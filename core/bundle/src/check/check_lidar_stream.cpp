// lidar.pcap: nanosecond pcap of Ethernet/IPv4/UDP frames from the rig's lidars, each a 1248-byte
// RS-16 MSOP or DIFOP payload on the port the rig gives it, in host-time order.
#include <array>
#include <cstring>
#include <exception>
#include <optional>
#include <vector>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/lidar_addresses.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/udp_frame.hpp"
#include "check_context.hpp"

namespace armap::bundle::check {
namespace {

constexpr std::array<std::uint8_t, 8> kMsopMagic{0x55, 0xAA, 0x05, 0x0A, 0x5A, 0xA5, 0x50, 0xA0};
constexpr std::array<std::uint8_t, 8> kDifopMagic{0xA5, 0xFF, 0x00, 0x5A, 0x11, 0x11, 0x55, 0x55};
constexpr std::size_t kPayloadBytes = 1248;

// The MSOP packet counter (bytes 1242..1245, +1 per packet) over UDP: datagrams can be lost,
// reordered or duplicated on the way, and the bundle keeps them as they came. `seen` remembers
// which of the last 64 counter values arrived, so a late packet fills its gap (not a loss) and a
// second copy is a duplicate (not a wrap of 2^32 - 1).
struct PacketCounter {
  bool have = false;
  std::uint32_t highest = 0;
  std::uint64_t seen = 0;  // bit k: highest - k arrived
  std::uint64_t missing = 0, reordered = 0, duplicates = 0, resets = 0;

  void observe(std::uint32_t index) {
    if (!have) {
      have = true;
      highest = index;
      seen = 1;
      return;
    }
    const CounterStep step = counter_step(highest, index, 32);
    if (step.repeated) {
      ++duplicates;
    } else if (!step.backwards) {
      seen = step.missing + 1 >= 64 ? 1 : (seen << (step.missing + 1)) | 1;
      missing += step.missing;
      highest = index;
    } else if (step.back_by < 64) {
      const std::uint64_t bit = std::uint64_t{1} << step.back_by;
      if (seen & bit) {
        ++duplicates;
      } else {
        seen |= bit;
        ++reordered;
        --missing;  // it was counted missing when a later one came first
      }
    } else {
      ++resets;  // a jump back this far is a restart of the lidar, not a late datagram
      highest = index;
      seen = 1;
    }
  }
};

struct PerLidar {
  std::uint64_t msop = 0, difop = 0, bad_blocks = 0;
  PacketCounter counter;
  HostNs last_difop_host = 0;
  bool have_difop = false;
  HostNs max_difop_gap_ns = 0;
  std::uint64_t unsynced = 0;
  TstUs first_header_tst = 0, last_header_tst = 0;
};

bool magic_is(std::span<const std::uint8_t> p, const std::array<std::uint8_t, 8>& magic) {
  return p.size() >= 8 && std::memcmp(p.data(), magic.data(), 8) == 0;
}

// MSOP bytes 20..29 (sensors.md §1.2): year-2000, month, day, h, m, s, ms BE, µs BE.
bool header_time(std::span<const std::uint8_t> p, std::size_t at, TstUs& out, int& year) {
  UtcDateTime u;
  u.year = 2000 + p[at];
  u.month = p[at + 1];
  u.day = p[at + 2];
  u.hour = p[at + 3];
  u.minute = p[at + 4];
  u.second = p[at + 5];
  const int ms = io::load_be16(p.data() + at + 6);
  const int us = io::load_be16(p.data() + at + 8);
  year = u.year;
  if (u.month < 1 || u.month > 12 || u.day < 1 || u.day > 31 || u.hour > 23 || u.minute > 59 || u.second > 60 ||
      ms > 999 || us > 999) {
    return false;
  }
  u.microsecond = ms * 1000 + us;
  out = tst_from_utc(u);
  return true;
}

}  // namespace

void check_lidar_stream(CheckContext& ctx) {
  StreamCount& count = ctx.streams[kLidarPcap];
  std::vector<PerLidar> lidars(ctx.rig.lidars.size());
  const LidarAddresses addresses(ctx.rig);
  std::uint64_t foreign = 0;
  bool have_prev = false;
  HostNs prev = 0;
  std::optional<io::PcapReader> opened;
  try {
    io::PcapReader& reader = opened.emplace(ctx.path(kLidarPcap));
    if (!reader.nanosecond())
      ctx.report.error("pcap-format", "lidar.pcap has microsecond timestamps; the bundle format uses nanoseconds");
    if (reader.linktype() != 1)
      ctx.report.error("pcap-format",
                       "lidar.pcap link type " + std::to_string(reader.linktype()) + ", expected 1 (Ethernet)");
    io::PcapRecord rec;
    while (reader.next(rec)) {
      const std::string where = std::string(kLidarPcap) + " record " + std::to_string(reader.records()) + ": ";
      if (!have_prev) ctx.lidar_first_host_ns = rec.host_ns;
      if (have_prev && rec.host_ns < prev) ctx.report.error("pcap-order", where + "host time goes backwards");
      have_prev = true;
      prev = rec.host_ns;
      ctx.lidar_last_host_ns = rec.host_ns;
      io::UdpView udp;
      const char* why = nullptr;
      if (!io::parse_udp_frame(rec.data, reader.linktype(), udp, &why)) {
        ctx.report.error("pcap-frame", where + "not an IPv4/UDP frame: " + (why ? why : "?"));
        continue;
      }
      const LidarMatch m = addresses.match(udp);
      const int index = m.lidar_index;
      const bool difop = m.is_difop;
      if (index >= 0) {
        const auto& l = ctx.rig.lidars[static_cast<std::size_t>(index)];
        if (udp.dst.ip != addresses.host_ip(static_cast<std::size_t>(index)))
          ctx.report.error("pcap-addr",
                           where + "sent to " + io::format_ipv4(udp.dst.ip) + ", the rig's host is " + l.host_ip);
        if (udp.src.port != udp.dst.port)
          ctx.report.error("pcap-addr", where + "source port differs from destination port (rig.md: they are equal)");
      }
      if (index < 0) {
        ++foreign;
        ctx.report.error("pcap-foreign", where + "datagram " + io::format_ipv4(udp.src.ip) + ":" +
                                             std::to_string(udp.src.port) + " -> port " + std::to_string(udp.dst.port) +
                                             " matches no lidar of the rig");
        continue;
      }
      PerLidar& L = lidars[static_cast<std::size_t>(index)];
      const auto p = udp.payload;
      if (p.size() != kPayloadBytes) {
        ctx.report.error("pcap-length", where + "payload of " + std::to_string(p.size()) + " bytes, RS-16 sends 1248");
        continue;
      }
      if (difop) {
        if (!magic_is(p, kDifopMagic) || p[1246] != 0x0F || p[1247] != 0xF0) {
          ctx.report.error("difop", where + "DIFOP port carries a payload without DIFOP magic/tail");
          continue;
        }
        ++L.difop;
        if (L.have_difop) L.max_difop_gap_ns = std::max(L.max_difop_gap_ns, rec.host_ns - L.last_difop_host);
        L.have_difop = true;
        L.last_difop_host = rec.host_ns;
        // byte 357: bit0 PPS valid, bit1 GPRMC valid, bit2 synced (sensors.md §1.5)
        if ((p[357] & 0x07) != 0x07) ++L.unsynced;
      } else {
        if (!magic_is(p, kMsopMagic) || p[1246] != 0x00 || p[1247] != 0xFF) {
          ctx.report.error("msop", where + "MSOP port carries a payload without MSOP magic/tail");
          continue;
        }
        for (int b = 0; b < 12; ++b) {
          const std::size_t at = 42 + 100 * static_cast<std::size_t>(b);
          const int az = io::load_be16(p.data() + at + 2);
          if (p[at] != 0xFF || p[at + 1] != 0xEE || az > 35999) ++L.bad_blocks;
        }
        L.counter.observe(io::load_be32(p.data() + 1242));
        TstUs t = 0;
        int year = 0;
        if (!header_time(p, 20, t, year)) {
          ctx.report.error("msop-time", where + "MSOP header time is not a valid date");
        } else {
          if (L.msop == 0) L.first_header_tst = t;
          L.last_header_tst = t;
        }
        ++L.msop;
      }
    }
    count.tail = reader.tail();
  } catch (const std::exception& e) {
    ctx.report.error("pcap-parse", e.what());
  }
  if (opened) count.records = opened->records();  // those read before a parse error too
  const double span_s = static_cast<double>(ctx.lidar_last_host_ns - ctx.lidar_first_host_ns) * 1e-9;
  ctx.report.figure("pcap records", fmt_count(count.records));
  for (std::size_t i = 0; i < lidars.size(); ++i) {
    const PerLidar& L = lidars[i];
    const std::string id = ctx.rig.lidars[i].id;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%llu MSOP (%.1f/s, %llu points), %llu DIFOP (largest gap %.0f ms)",
                  static_cast<unsigned long long>(L.msop), span_s > 0 ? L.msop / span_s : 0.0,
                  static_cast<unsigned long long>(L.msop * 384), static_cast<unsigned long long>(L.difop),
                  static_cast<double>(L.max_difop_gap_ns) * 1e-6);
    ctx.report.figure(id, buf);
    if (L.msop == 0) ctx.report.error("lidar-missing", id + ": no MSOP packets in lidar.pcap");
    if (L.difop == 0)
      ctx.report.error("lidar-missing", id + ": no DIFOP packets (the drivers need its vertical angles)");
    if (L.bad_blocks > 0)
      ctx.report.error("msop",
                       id + ": " + fmt_count(L.bad_blocks) + " data blocks without FF EE flag or with azimuth > 35999");
    const PacketCounter& k = L.counter;
    if (k.missing > 0)
      ctx.report.warning("lidar-loss", id + ": " + fmt_count(k.missing) + " MSOP packets missing (counter gaps)");
    if (k.reordered > 0)
      ctx.report.warning("lidar-order", id + ": " + fmt_count(k.reordered) + " MSOP packets arrived out of order");
    if (k.duplicates > 0)
      ctx.report.warning("lidar-duplicate", id + ": " + fmt_count(k.duplicates) + " MSOP packets arrived twice");
    if (k.resets > 0)
      ctx.report.warning("lidar-reset", id + ": the MSOP packet counter restarted " + fmt_count(k.resets) + " times");
    if (L.have_difop && L.max_difop_gap_ns > 250'000'000)
      ctx.report.warning("difop-gap", id + ": DIFOP gap above 250 ms (sent every 100 ms)");
    if (L.unsynced > 0)
      ctx.report.warning("lidar-sync",
                         id + ": " + fmt_count(L.unsynced) + " DIFOPs report the lidar not synced to PPS/GPRMC");
    if (ctx.last_pps_tst_us > 0 && L.msop > 0 &&
        (L.first_header_tst < ctx.first_pps_tst_us - 2 * kUsPerSecond ||
         L.last_header_tst > ctx.last_pps_tst_us + 2 * kUsPerSecond)) {
      ctx.report.error("lidar-time", id + ": MSOP header times (" + format_iso8601(L.first_header_tst) + " .. " +
                                         format_iso8601(L.last_header_tst) +
                                         ") lie outside the time server's PPS span");
    }
  }
  if (foreign > 0) ctx.report.figure("foreign datagrams", fmt_count(foreign));
}

}  // namespace armap::bundle::check
