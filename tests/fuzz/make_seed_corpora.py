#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (run once; the fuzzers then grow and -merge them).

Seeds come only from data the repository may hold (tests/fuzz/README.md):
  - pcap_reader: the first frames of a simulated lidar.pcap (armap-sim), and a cut-off copy;
  - candump:     the first lines of a simulated can.log, and a cut-off copy;
  - xbus_framer: a few real MTData2 messages from xsens-mtig710-einride (MIT, Copyright 2020
                 Einride AB) and from a simulated imu.xbus, each with a chunk-size byte in front;
  - mtdata2:     the same streams with mode byte 1 (framed), and their first MTData2 payload
                 alone with mode byte 0;
  - rs16:        simulated RS-16 packets: one MSOP, one DIFOP, and a DIFOP + 3 MSOP stream;
  - ts_codec:    the simulated can.log lines as binary frames (mode 0) and as text (mode 1);
  - cloud_reader: 6-point clouds laid out as armap writes them (PCD binary and ascii, PLY binary
                 and ascii, stamp comment, float32 t), the old double-t layout, and the PCD as
                 PCL's binary_compressed (made with pcl_convert_pcd_ascii_binary when installed);
                 byte 0 even = PCD, odd = PLY;
  - image_reader: the simulated bundle's first lens image and a depth map (simulate it with
                 --image-scale 0.02: 46 x 77 pixels), and cut-off copies; byte 0 even = JPEG,
                 odd = 16-bit PNG.
The RS-16 washing-house capture has no licence: none of its bytes may be committed.

usage: make_seed_corpora.py SIM_BUNDLE_DIR XSENS_EINRIDE_DIR OUT_CORPUS_DIR
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile


def pcap_frames(path, count, want):
    with open(path, "rb") as f:
        header = f.read(24)
        frames = []
        while len(frames) < count:
            rh = f.read(16)
            if len(rh) < 16:
                break
            caplen = struct.unpack("<I", rh[8:12])[0]
            body = f.read(caplen)
            dst_port = struct.unpack(">H", body[36:38])[0]
            if want(dst_port):
                frames.append(rh + body)
        return header, frames


def xbus_messages(data, count):
    out, i = [], 0
    while i + 4 < len(data) and len(out) < count:
        if data[i] != 0xFA:
            i += 1
            continue
        n, h = data[i + 3], 4
        if n == 0xFF:
            n, h = (data[i + 4] << 8) | data[i + 5], 6
        msg = data[i:i + h + n + 1]
        if sum(msg[1:]) % 256 == 0:
            out.append(msg)
            i += len(msg)
        else:
            i += 1
    return out


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def main():
    sim, xsens, out = sys.argv[1:4]
    cloud_seeds(out)
    for t in ("pcap_reader", "candump", "xbus_framer", "mtdata2", "rs16", "ts_codec", "image_reader"):
        os.makedirs(os.path.join(out, t), exist_ok=True)

    with open(os.path.join(sim, "camera", "1", "lens0.jpg"), "rb") as f:
        jpeg = f.read()
    with open(os.path.join(sim, "ground_truth", "depth", "1", "lens1.png"), "rb") as f:
        png = f.read()
    write(os.path.join(out, "image_reader", "seed-lens.jpg"), b"\x00" + jpeg)
    write(os.path.join(out, "image_reader", "seed-lens-cut.jpg"), b"\x00" + jpeg[:len(jpeg) * 2 // 3])
    write(os.path.join(out, "image_reader", "seed-depth.png"), b"\x01" + png)
    write(os.path.join(out, "image_reader", "seed-depth-cut.png"), b"\x01" + png[:len(png) * 2 // 3])

    header, msop = pcap_frames(os.path.join(sim, "lidar.pcap"), 2, lambda p: p in (6699, 6700))
    _, difop = pcap_frames(os.path.join(sim, "lidar.pcap"), 1, lambda p: p in (7788, 7789))
    whole = header + b"".join(msop + difop)
    write(os.path.join(out, "pcap_reader", "seed-sim-msop-difop.pcap"), whole)
    write(os.path.join(out, "pcap_reader", "seed-sim-cut-tail.pcap"), whole[:-700])

    with open(os.path.join(sim, "can.log"), "rb") as f:
        lines = f.read().split(b"\n")[:24]
    log = b"\n".join(lines) + b"\n"
    write(os.path.join(out, "candump", "seed-sim-can.log"), log)
    write(os.path.join(out, "candump", "seed-sim-can-cut.log"), log[:-9])

    # ts_codec: "(sec.usec) can0 ID#DATA" -> can_id u32 LE, DLC, 8 data bytes.
    binary = b""
    for line in lines:
        if not line:
            continue
        ident, data = line.split(b" ")[2].split(b"#")
        payload = bytes.fromhex(data.decode())
        binary += struct.pack("<IB", int(ident, 16), len(payload)) + payload.ljust(8, b"\x00")
    write(os.path.join(out, "ts_codec", "seed-sim-frames.bin"), b"\x00" + binary)
    write(os.path.join(out, "ts_codec", "seed-sim-can.log"), b"\x01" + log)

    # rs16: payloads of lidar_h (MSOP 6699, DIFOP 7788); config byte: bits 5-6 = 1 (600 rpm),
    # strongest return, low bits = mode (rs16_fuzz.cpp).
    _, h_msop = pcap_frames(os.path.join(sim, "lidar.pcap"), 3, lambda p: p == 6699)
    _, h_difop = pcap_frames(os.path.join(sim, "lidar.pcap"), 1, lambda p: p == 7788)
    payload = lambda rec: rec[16 + 42:]
    write(os.path.join(out, "rs16", "seed-sim-msop.bin"), bytes([0x20]) + payload(h_msop[0]))
    write(os.path.join(out, "rs16", "seed-sim-difop.bin"), bytes([0x21]) + payload(h_difop[0]))
    stream = b""
    for kind, rec in [(1, h_difop[0])] + [(0, m) for m in h_msop]:
        p = payload(rec)
        stream += struct.pack("<BH", kind, len(p)) + p
    write(os.path.join(out, "rs16", "seed-sim-stream.bin"), bytes([0x22]) + stream)

    for n in (1, 4):
        with open(os.path.join(xsens, str(n), "output.bin"), "rb") as f:
            msgs = xbus_messages(f.read(), 3)
        write(os.path.join(out, "xbus_framer", f"seed-einride-{n}.bin"), bytes([63]) + b"".join(msgs))
    with open(os.path.join(sim, "imu.xbus"), "rb") as f:
        msgs = xbus_messages(f.read(), 4)
    stream = b"".join(msgs)
    write(os.path.join(out, "xbus_framer", "seed-sim-imu.bin"), bytes([0]) + stream)
    # Garbage before a message and a message cut short: the framer's resync and tail paths.
    write(os.path.join(out, "xbus_framer", "seed-sim-garbage-tail.bin"),
          bytes([6]) + b"\x00\xfa\xff\x36" + stream[:-5])

    for name in sorted(os.listdir(os.path.join(out, "xbus_framer"))):
        with open(os.path.join(out, "xbus_framer", name), "rb") as f:
            stream = f.read()[1:]
        write(os.path.join(out, "mtdata2", name), b"\x01" + stream)
        msgs = xbus_messages(stream, 1)
        if msgs:
            m = msgs[0]
            h = 6 if m[3] == 0xFF else 4
            write(os.path.join(out, "mtdata2", name.replace(".bin", "-payload.bin")), b"\x00" + m[h:-1])


def cloud_seeds(out):
    d = os.path.join(out, "cloud_reader")
    os.makedirs(d, exist_ok=True)
    pts = [(0.5 * i, -1.0 + i, 2.0 - 0.25 * i, 10.0 * i, i % 16, -0.05 + 0.02 * i) for i in range(6)]
    stamp = "armap stamp_tst_us 1778578000123456 (2026-05-12T09:26:40.123456Z; t = float32 seconds from it)"

    def pcd(data, t_size):
        h = ("# .PCD v0.7 - Point Cloud Data file format\n# %s\nVERSION 0.7\nFIELDS x y z intensity ring t\n"
             "SIZE 4 4 4 4 2 %d\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH 6\nHEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA %s\n" % (stamp if t_size == 4 else "old", t_size, data))
        if data == "ascii":
            return (h + "".join("%r %r %r %r %d %r\n" % p for p in pts)).encode()
        fmt = "<ffffH" + ("f" if t_size == 4 else "d")
        return h.encode() + b"".join(struct.pack(fmt, *p) for p in pts)

    def ply(fmt, order):
        h = ("ply\nformat %s 1.0\ncomment written by armap\ncomment %s\nelement vertex 6\nproperty float x\n"
             "property float y\nproperty float z\nproperty float intensity\nproperty uint16 ring\n"
             "property float t\nend_header\n" % (fmt, stamp))
        if fmt == "ascii":
            return (h + "".join("%r %r %r %r %d %r\n" % p for p in pts)).encode()
        return h.encode() + b"".join(struct.pack(order + "ffffHf", *p) for p in pts)

    write(os.path.join(d, "seed-armap-binary.pcd"), b"\x00" + pcd("binary", 4))
    write(os.path.join(d, "seed-armap-ascii.pcd"), b"\x00" + pcd("ascii", 4))
    write(os.path.join(d, "seed-armap-old-double-t.pcd"), b"\x00" + pcd("binary", 8))
    write(os.path.join(d, "seed-armap-le.ply"), b"\x01" + ply("binary_little_endian", "<"))
    write(os.path.join(d, "seed-armap-be.ply"), b"\x01" + ply("binary_big_endian", ">"))
    write(os.path.join(d, "seed-armap-ascii.ply"), b"\x01" + ply("ascii", ""))
    if shutil.which("pcl_convert_pcd_ascii_binary"):
        with tempfile.TemporaryDirectory() as tmp:
            src, dst = os.path.join(tmp, "in.pcd"), os.path.join(tmp, "out.pcd")
            write(src, pcd("binary", 4))
            subprocess.run(["pcl_convert_pcd_ascii_binary", src, dst, "2"], check=True, stdout=subprocess.DEVNULL)
            with open(dst, "rb") as f:
                write(os.path.join(d, "seed-pcl-binary-compressed.pcd"), b"\x00" + f.read())


if __name__ == "__main__":
    main()
