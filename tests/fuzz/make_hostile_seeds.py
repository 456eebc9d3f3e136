#!/usr/bin/env python3
"""Writes the hostile seeds of the reader and RS-16 fuzz targets from their committed seeds:
what a power cut and a network leave (core/io/include/armap/io/dropped_tail.hpp,
drivers/robosense/include/armap/robosense/msop_reorder.hpp). They run as regression
tests in every build like the rest of the corpus.

  - pcap_reader: a zero fill after the last record and after a cut one, a garbage tail, an
                 impossible header in the middle (records resume after it);
  - candump:     zero fills of 1 and 4 KiB, a cut line then zeros, a garbage tail, a bad line
                 with frames after it;
  - xbus_framer: a zero fill, a message cut then zeros, a last message with a zero checksum;
  - rs16:        the DIFOP + 3 MSOP stream with two MSOP swapped, one duplicated, one 10 places late.

usage: make_hostile_seeds.py CORPUS_DIR   (tests/fuzz/corpus)
"""
import os
import struct
import sys


def read(path):
    with open(path, "rb") as f:
        return f.read()


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def garbage(n, seed):
    out, x = bytearray(), seed * 0x9E3779B97F4A7C15 + 1
    for _ in range(n):
        x ^= (x << 13) & 0xFFFFFFFFFFFFFFFF
        x ^= x >> 7
        x ^= (x << 17) & 0xFFFFFFFFFFFFFFFF
        out.append((x >> 24) & 0xFF)
    return bytes(out)


def pcap_seeds(corpus):
    src = read(os.path.join(corpus, "pcap_reader", "seed-sim-msop-difop.pcap"))
    header, records, at = src[:24], [], 24
    while at + 16 <= len(src):
        n = 16 + struct.unpack("<I", src[at + 8:at + 12])[0]
        records.append(src[at:at + n])
        at += n
    whole = header + b"".join(records)
    d = os.path.join(corpus, "pcap_reader")
    write(os.path.join(d, "hostile-zero-fill.pcap"), whole + bytes(4096))
    cut = header + b"".join(records[:-1]) + records[-1][:40]
    write(os.path.join(d, "hostile-cut-then-zero-fill.pcap"), cut + bytes(4096))
    write(os.path.join(d, "hostile-garbage-tail.pcap"), whole + garbage(700, 3))
    bad = bytearray(records[1])
    bad[8:12] = struct.pack("<I", 0xFFFFFFF0)
    write(os.path.join(d, "hostile-middle-damage.pcap"), header + records[0] + bytes(bad[:16]) + b"".join(records[1:]))


def candump_seeds(corpus):
    src = read(os.path.join(corpus, "candump", "seed-sim-can.log"))
    lines = src.split(b"\n")[:-1]
    whole = b"\n".join(lines) + b"\n"
    d = os.path.join(corpus, "candump")
    write(os.path.join(d, "hostile-zero-fill-1k.log"), whole + bytes(1024))
    write(os.path.join(d, "hostile-zero-fill-4k.log"), whole + bytes(4096))
    write(os.path.join(d, "hostile-cut-then-zero-fill.log"), whole + lines[0][:17] + bytes(2048))
    write(os.path.join(d, "hostile-garbage-tail.log"), whole + garbage(600, 5))
    middle = lines[:3] + [b"(1700000000.1) can0 XYZ#00"] + lines[3:]
    write(os.path.join(d, "hostile-middle-damage.log"), b"\n".join(middle) + b"\n")


def xbus_seeds(corpus):
    src = read(os.path.join(corpus, "xbus_framer", "seed-sim-imu.bin"))
    d = os.path.join(corpus, "xbus_framer")
    write(os.path.join(d, "hostile-zero-fill.bin"), src + bytes(2048))
    write(os.path.join(d, "hostile-cut-then-zero-fill.bin"), src[:-7] + bytes(1024))
    mid = 0x36
    k = (256 - (0xFF + mid + 1) % 256) % 256  # payload byte that makes the checksum 0
    body = bytes([0xFF, mid, 1, k])
    msg = bytes([0xFA]) + body + bytes([(-sum(body)) % 256])
    assert msg[-1] == 0
    write(os.path.join(d, "hostile-zero-checksum-last.bin"), src + msg)


def rs16_seeds(corpus):
    src = read(os.path.join(corpus, "rs16", "seed-sim-stream.bin"))
    config, records, at = src[:1], [], 1
    while at + 3 <= len(src):
        n = src[at + 1] | (src[at + 2] << 8)
        records.append(src[at:at + 3 + n])
        at += 3 + n
    difop, msop = records[0], records[1:]
    d = os.path.join(corpus, "rs16")
    write(os.path.join(d, "hostile-swapped-msop.bin"), config + difop + msop[0] + msop[2] + msop[1])
    write(os.path.join(d, "hostile-duplicate-msop.bin"), config + difop + msop[0] + msop[1] + msop[1] + msop[2])
    late = [msop[0], msop[2]] + [msop[2]] * 10 + [msop[1]]
    write(os.path.join(d, "hostile-late-msop.bin"), config + difop + b"".join(late))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    corpus = sys.argv[1]
    pcap_seeds(corpus)
    candump_seeds(corpus)
    xbus_seeds(corpus)
    rs16_seeds(corpus)


if __name__ == "__main__":
    main()
