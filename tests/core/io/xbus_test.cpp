#include <gtest/gtest.h>

#include <chrono>
#include <numeric>
#include <random>

#include "armap/io/io_error.hpp"
#include "armap/io/xbus_stream.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes payload_of(std::size_t n, std::uint8_t seed) {
  Bytes p(n);
  // 0xFA-free payloads where a test needs exact byte accounting across cuts.
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>((seed + i * 3) % 0xF0);
  return p;
}

void append(Bytes& a, const Bytes& b) { a.insert(a.end(), b.begin(), b.end()); }

struct Framed {
  std::vector<XbusMessage> messages;
  std::uint64_t garbage = 0, bad = 0, tail = 0;
};

Framed frame_all(const Bytes& stream, std::size_t chunk, XbusFramer framer = XbusFramer()) {
  Framed f;
  XbusMessage m;
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    framer.push(std::span(stream).subspan(i, std::min(chunk, stream.size() - i)));
    while (framer.next(m)) f.messages.push_back(m);
  }
  framer.finish();
  while (framer.next(m)) f.messages.push_back(m);
  f.garbage = framer.garbage_bytes();
  f.bad = framer.bad_checksums();
  f.tail = framer.truncated_tail_bytes();
  EXPECT_EQ(framer.messages(), f.messages.size());
  return f;
}

std::uint64_t wire_size(const XbusMessage& m) { return m.payload.size() + (m.payload.size() >= 255 ? 7 : 5); }

// Worked examples from Scottapotamas/xsens-mti docs/mtmanager_packets.md (sensors.md §2.1).
TEST(XbusEncode, MatchesPublishedPackets) {
  EXPECT_EQ(xbus_encode(0x30, {}), (Bytes{0xFA, 0xFF, 0x30, 0x00, 0xD1}));  // GoToConfig
  EXPECT_EQ(xbus_encode(0x10, {}), (Bytes{0xFA, 0xFF, 0x10, 0x00, 0xF1}));  // GoToMeasurement
  EXPECT_EQ(xbus_encode(0x00, {}), (Bytes{0xFA, 0xFF, 0x00, 0x00, 0x01}));  // ReqDID
  EXPECT_EQ(xbus_encode(0x12, {}), (Bytes{0xFA, 0xFF, 0x12, 0x00, 0xEF}));  // ReqFWRev
}

TEST(XbusEncode, ExtendedLengthExactlyFrom255Bytes) {
  const Bytes p254 = xbus_encode(0x36, payload_of(254, 1));
  EXPECT_EQ(p254.size(), 254U + 5U);
  EXPECT_EQ(p254[3], 0xFE);
  const Bytes p255 = xbus_encode(0x36, payload_of(255, 1));
  ASSERT_EQ(p255.size(), 255U + 7U);
  EXPECT_EQ(p255[3], 0xFF);
  EXPECT_EQ(p255[4], 0x00);
  EXPECT_EQ(p255[5], 0xFF);
  const Bytes p2000 = xbus_encode(0x36, payload_of(2000, 1), 0x01);
  EXPECT_EQ(p2000[1], 0x01);
  EXPECT_EQ((p2000[4] << 8) | p2000[5], 2000);
  for (const Bytes* b : {&p254, &p255, &p2000}) {
    const unsigned sum = std::accumulate(b->begin() + 1, b->end(), 0U);
    EXPECT_EQ(sum % 256, 0U);
  }
  EXPECT_THROW(xbus_encode(0x36, payload_of(kXbusMaxPayload + 1, 0)), std::length_error);
  Bytes out{0xAA};
  xbus_encode_append(out, 0x30, {});
  EXPECT_EQ(out, (Bytes{0xAA, 0xFA, 0xFF, 0x30, 0x00, 0xD1}));
}

TEST(XbusFramer, SameMessagesWhateverTheChunking) {
  Bytes stream;
  std::vector<Bytes> payloads;
  for (int i = 0; i < 30; ++i) {
    payloads.push_back(payload_of(static_cast<std::size_t>(i * 37 % 400), static_cast<std::uint8_t>(i)));
    append(stream, xbus_encode(static_cast<std::uint8_t>(0x30 + i), payloads.back()));
  }
  for (std::size_t chunk : {1UL, 2UL, 3UL, 7UL, 64UL, 1000UL, 100000UL}) {
    const Framed f = frame_all(stream, chunk);
    ASSERT_EQ(f.messages.size(), payloads.size()) << "chunk " << chunk;
    std::uint64_t offset = 0;
    for (std::size_t i = 0; i < payloads.size(); ++i) {
      EXPECT_EQ(f.messages[i].mid, 0x30 + i);
      EXPECT_EQ(f.messages[i].bus_id, 0xFF);
      EXPECT_EQ(f.messages[i].payload, payloads[i]);
      EXPECT_EQ(f.messages[i].stream_offset, offset);
      offset += wire_size(f.messages[i]);
    }
    EXPECT_EQ(f.garbage, 0U);
    EXPECT_EQ(f.bad, 0U);
    EXPECT_EQ(f.tail, 0U);
  }
}

TEST(XbusFramer, CountsGarbageAndResynchronises) {
  Bytes stream{0x00, 0x13, 0xFA, 0x55};  // line noise, including a lone preamble
  append(stream, xbus_encode(0x36, payload_of(10, 0)));
  append(stream, Bytes{0xFF, 0xFF, 0xFF});
  append(stream, xbus_encode(0x36, payload_of(20, 0)));
  const Framed f = frame_all(stream, 5);
  ASSERT_EQ(f.messages.size(), 2U);
  EXPECT_EQ(f.messages[0].stream_offset, 4U);
  EXPECT_EQ(f.messages[1].stream_offset, 4U + 15U + 3U);
  EXPECT_EQ(f.garbage, 7U);
  EXPECT_EQ(f.tail, 0U);
}

TEST(XbusFramer, BadChecksumSkipsOneByteOnly) {
  Bytes a = xbus_encode(0x36, payload_of(30, 1));
  a[10] ^= 0x01;
  Bytes stream = a;
  append(stream, xbus_encode(0x37, payload_of(3, 2)));
  const Framed f = frame_all(stream, 4);
  ASSERT_EQ(f.messages.size(), 1U);
  EXPECT_EQ(f.messages[0].mid, 0x37);
  EXPECT_EQ(f.bad, 1U);
  EXPECT_EQ(f.garbage, a.size());
}

// A corrupted LEN makes the broken message claim the bytes of the next one; the next one must
// still come out, because the framer resumes one byte after the failed preamble.
TEST(XbusFramer, ACorruptLengthDoesNotHideTheNextMessage) {
  Bytes a = xbus_encode(0x36, payload_of(8, 1));
  a[3] = 40;  // claims 40 bytes: reaches well into b
  const Bytes b = xbus_encode(0x36, payload_of(12, 2));
  const Bytes c = xbus_encode(0x36, payload_of(40, 3));
  Bytes stream = a;
  append(stream, b);
  append(stream, c);
  const Framed f = frame_all(stream, 1);
  ASSERT_EQ(f.messages.size(), 2U);
  EXPECT_EQ(f.messages[0].payload, payload_of(12, 2));
  EXPECT_EQ(f.messages[0].stream_offset, a.size());
  EXPECT_EQ(f.messages[1].payload, payload_of(40, 3));
  EXPECT_EQ(f.bad, 1U);
  EXPECT_EQ(f.garbage, a.size());
}

TEST(XbusFramer, PreamblesInsidePayloadsAreData) {
  const Bytes p{0xFA, 0xFF, 0x36, 0x00, 0xCB, 0xFA};  // a whole fake message inside the payload
  const Framed f = frame_all(xbus_encode(0x36, p), 3);
  ASSERT_EQ(f.messages.size(), 1U);
  EXPECT_EQ(f.messages[0].payload, p);
}

TEST(XbusFramer, ImplausibleExtendedLengthDoesNotStall) {
  XbusFramer framer;
  const Bytes fake{0xFA, 0xFF, 0x36, 0xFF, 0x20, 0x00};  // claims 8192 > 8185 bytes
  framer.push(fake);
  framer.push(xbus_encode(0x36, payload_of(5, 0)));
  XbusMessage m;
  ASSERT_TRUE(framer.next(m));  // delivered now, not after 8 KiB more
  EXPECT_EQ(m.stream_offset, fake.size());
  EXPECT_EQ(framer.garbage_bytes(), fake.size());
  EXPECT_EQ(framer.bad_checksums(), 0U);
}

TEST(XbusFramer, MaxPayloadIsConfigurable) {
  Bytes stream = xbus_encode(0x36, payload_of(300, 0));
  append(stream, xbus_encode(0x36, payload_of(4, 0)));
  const Framed f = frame_all(stream, 50, XbusFramer(254));
  ASSERT_EQ(f.messages.size(), 1U);
  EXPECT_EQ(f.messages[0].payload.size(), 4U);
  EXPECT_EQ(f.garbage, 307U);
}

TEST(XbusFramer, IncompleteLastMessageIsTheTail) {
  Bytes stream = xbus_encode(0x36, payload_of(10, 0));
  const Bytes b = xbus_encode(0x36, payload_of(50, 0));
  append(stream, Bytes(b.begin(), b.begin() + 20));
  const Framed f = frame_all(stream, 7);
  EXPECT_EQ(f.messages.size(), 1U);
  EXPECT_EQ(f.tail, 20U);
  EXPECT_EQ(f.garbage, 0U);
}

TEST(XbusFramer, AFalsePreambleNearTheEndIsGarbageNotTail) {
  Bytes stream = xbus_encode(0x36, payload_of(10, 0));
  append(stream, Bytes{0xFA, 0x12, 0x34, 0x40});  // claims 64 bytes that never come
  append(stream, xbus_encode(0x36, payload_of(6, 0)));
  const Framed f = frame_all(stream, 100);
  ASSERT_EQ(f.messages.size(), 2U);
  EXPECT_EQ(f.garbage, 4U);
  EXPECT_EQ(f.tail, 0U);
}

TEST(XbusFramer, NoAllocationAfterWarmUp) {
  Bytes stream = xbus_encode(0x36, payload_of(400, 0));  // largest first
  for (int i = 0; i < 200; ++i) append(stream, xbus_encode(0x36, payload_of(static_cast<std::size_t>(i % 300), 1)));
  XbusFramer framer;
  XbusMessage m;
  framer.push(std::span(stream).first(1024));
  ASSERT_TRUE(framer.next(m));
  const std::uint8_t* payload = m.payload.data();
  for (std::size_t i = 1024; i < stream.size(); i += 1024) {
    framer.push(std::span(stream).subspan(i, std::min<std::size_t>(1024, stream.size() - i)));
    while (framer.next(m)) ASSERT_EQ(m.payload.data(), payload);
  }
  EXPECT_EQ(framer.messages(), 201U);
}

TEST(XbusFramer, PushAfterFinishIsALogicError) {
  XbusFramer framer;
  framer.finish();
  EXPECT_THROW(framer.push(Bytes{1}), std::logic_error);
}

// Whatever the bytes, every byte ends up in exactly one of: a message, garbage, the tail.
TEST(XbusFramer, RandomStreamsAccountForEveryByte) {
  std::mt19937_64 rng(1234);
  std::uint64_t total_messages = 0;
  for (int i = 0; i < 2000; ++i) {
    Bytes stream;
    for (int k = static_cast<int>(rng() % 6); k > 0; --k) {
      if (rng() % 2 == 0) {
        append(stream, test::random_bytes(rng, rng() % 40));
      } else {
        Bytes m = xbus_encode(static_cast<std::uint8_t>(rng()), test::random_bytes(rng, rng() % 300));
        if (rng() % 4 == 0) m[rng() % m.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
        append(stream, m);
      }
    }
    if (rng() % 3 == 0 && !stream.empty()) stream.resize(rng() % stream.size());
    const Framed f = frame_all(stream, 1 + rng() % 50);
    std::uint64_t used = 0;
    for (const XbusMessage& m : f.messages) used += wire_size(m);
    ASSERT_EQ(used + f.garbage + f.tail, stream.size()) << "stream " << i;
    total_messages += f.messages.size();
  }
  EXPECT_GT(total_messages, 1000U);
}

// Dense false preambles claiming long (but plausible) extended lengths: with per-candidate summing
// this took 0.8 s per MB (measured); with running sums it is ~6 ms per MB. The 2 s bound for 1 MB
// leaves a wide margin for sanitizer builds and a loaded CI machine while still catching a
// return to quadratic behaviour.
TEST(XbusFramer, DenseFalsePreamblesStayLinear) {
  Bytes evil;
  for (int i = 0; i < 1'000'000 / 6; ++i) evil.insert(evil.end(), {0xFA, 0xFF, 0x36, 0xFF, 0x1F, 0xF0});
  const auto start = std::chrono::steady_clock::now();
  const Framed f = frame_all(evil, 4096);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(f.messages.empty());
  EXPECT_EQ(f.garbage + f.tail, evil.size());
  EXPECT_LT(seconds, 2.0);
}

TEST(XbusFileReader, TruncatedTailAtEveryCut) {
  test::TempDir dir;
  Bytes stream;
  std::vector<std::uint64_t> ends;
  for (int i = 0; i < 4; ++i) {
    append(stream, xbus_encode(0x36, payload_of(static_cast<std::size_t>(20 + 90 * i), static_cast<std::uint8_t>(i))));
    ends.push_back(stream.size());
  }
  const std::string path = dir.path("imu.xbus");
  for (std::size_t n = 0; n <= stream.size(); ++n) {
    test::write_file(path, Bytes(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(n)));
    XbusFileReader r(path);
    XbusMessage m;
    std::uint64_t got = 0;
    while (r.next(m)) ++got;
    std::uint64_t end = 0, expected = 0;
    for (std::uint64_t e : ends) {
      if (e <= n) {
        end = e;
        ++expected;
      }
    }
    EXPECT_EQ(got, expected) << "cut at " << n;
    EXPECT_EQ(r.records(), expected);
    EXPECT_EQ(r.truncated_tail_bytes(), n - end) << "cut at " << n;
    EXPECT_EQ(r.garbage_bytes(), 0U) << "cut at " << n;
  }
}

// A power loss on a journalling file system leaves zeros after the last bytes written. They are
// the dropped tail, not line garbage; so is a message they cut short. A message that merely ends
// in a zero checksum at the end of the file is a message.
// Every message of the file at `path`: how many, and the reader after the end (for its tail).
std::uint64_t read_to_end(XbusFileReader& r) {
  XbusMessage m;
  std::uint64_t n = 0;
  while (r.next(m)) ++n;
  return n;
}

TEST(XbusFileReader, ZeroFillAndTheMessageItCutAreTheTail) {
  test::TempDir dir;
  const std::string path = dir.path("imu.xbus");
  Bytes stream;
  for (int i = 0; i < 3; ++i) append(stream, xbus_encode(0x36, payload_of(40, static_cast<std::uint8_t>(i))));
  const std::size_t three = stream.size();
  Bytes fill = stream;
  fill.resize(fill.size() + 4096, 0);
  test::write_file(path, fill);
  {
    XbusFileReader r(path);
    EXPECT_EQ(read_to_end(r), 3U);
    EXPECT_EQ(r.tail().offset, three);
    EXPECT_EQ(r.tail().bytes, 4096U);
    EXPECT_EQ(r.garbage_bytes(), 0U);
    EXPECT_EQ(describe(r.tail(), "imu.xbus", "message"),
              "imu.xbus: 4,096 bytes after the last complete message dropped (zero-filled)");
  }
  Bytes cut = stream;
  append(cut, xbus_encode(0x36, payload_of(40, 9)));
  cut.resize(three + 20);  // the fourth message cut after 20 of its 45 bytes
  cut.resize(cut.size() + 1024, 0);
  test::write_file(path, cut);
  {
    XbusFileReader r(path);
    EXPECT_EQ(read_to_end(r), 3U);
    EXPECT_EQ(r.tail().offset, three);
    EXPECT_EQ(r.tail().bytes, 20U + 1024U);
    EXPECT_EQ(r.tail().zero_bytes, 1024U);
    EXPECT_FALSE(r.tail().garbage);
    EXPECT_EQ(r.garbage_bytes(), 0U);
  }
  // Line garbage before the fill stays garbage: the line may have produced it.
  Bytes noisy = stream;
  append(noisy, Bytes{0x11, 0x22, 0x33});
  noisy.resize(noisy.size() + 100, 0);
  test::write_file(path, noisy);
  {
    XbusFileReader r(path);
    read_to_end(r);
    EXPECT_EQ(r.tail().offset, three + 3);
    EXPECT_EQ(r.tail().bytes, 100U);
    EXPECT_EQ(r.garbage_bytes(), 3U);
  }
  // A last message whose checksum byte is 0.
  const std::uint8_t k = static_cast<std::uint8_t>(256 - (0xFF + 0x36 + 1) % 256);
  Bytes zero_cs = stream;
  append(zero_cs, xbus_encode(0x36, Bytes{k}));
  ASSERT_EQ(zero_cs.back(), 0);
  test::write_file(path, zero_cs);
  {
    XbusFileReader r(path);
    EXPECT_EQ(read_to_end(r), 4U);
    EXPECT_TRUE(r.tail().empty());
  }
}

TEST(XbusFileReader, MissingFileIsAnIoError) {
  test::TempDir dir;
  EXPECT_THROW(XbusFileReader(dir.path("nope.xbus")), IoError);
}

// Golden: einride/xsens-go's raw MTi-G-710 captures (SOURCE.md: 100 MTData2 messages each, all
// checksums valid). Re-encoding what we framed must give back the file byte for byte, which
// proves that no byte was lost, invented or reordered.
TEST(XbusRealData, EinrideCapturesFrameExactly) {
  for (int set = 1; set <= 5; ++set) {
    ARMAP_REQUIRE_SHARED(path, "xsens-mtig710-einride/" + std::to_string(set) + "/output.bin");
    XbusFileReader r(path);
    XbusMessage m;
    Bytes reencoded;
    std::uint64_t expected_offset = 0;
    while (r.next(m)) {
      EXPECT_EQ(m.mid, 0x36) << "set " << set;
      EXPECT_EQ(m.bus_id, 0xFF);
      EXPECT_EQ(m.stream_offset, expected_offset);
      xbus_encode_append(reencoded, m.mid, m.payload, m.bus_id);
      expected_offset = reencoded.size();
    }
    EXPECT_EQ(r.records(), 100U) << "set " << set;
    EXPECT_EQ(r.garbage_bytes(), 0U) << "set " << set;
    EXPECT_EQ(r.bad_checksums(), 0U) << "set " << set;
    EXPECT_EQ(r.truncated_tail_bytes(), 0U) << "set " << set;
    EXPECT_TRUE(reencoded == test::read_file(path)) << "set " << set;
  }
}

}  // namespace
}  // namespace armap::io
