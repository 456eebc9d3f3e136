// parse_rig_config() / load_rig_config(): the rig file's schema and its checks.
//
// Each section is one function that asks the YamlReader for its keys in file order; the reader
// turns everything the file has beyond that into unknown-key errors. The limits below come from
// rig.md and the vendor manuals (research/sensors.md); where the hardware allows a wider range
// than this rig uses, the wider range is accepted so a recalibrated or re-cabled rig still loads.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "armap/config/rig_config.hpp"
#include "scalar_text.hpp"
#include "utf8_text.hpp"
#include "yaml_reader.hpp"

namespace armap::config {
namespace {

using detail::deg_to_rad;
using detail::MapReader;
using detail::NodeReader;
using detail::UniqueValues;

// A backpack is well under a metre across; 10 m catches millimetres typed as metres.
constexpr double kMaxMountingOffsetM = 10.0;
// RS-16 datasheet range is 150 m; leave headroom for other firmware but catch unit slips.
constexpr double kMaxLidarRangeM = 200.0;
// The RS-16 has 16 lasers spanning -15..+15 deg; beyond +-30 deg is a typo or another sensor.
constexpr double kMaxVerticalAngleDeg = 30.0;
// HOST_CAM_TRIGGER's lens mask is one byte (rig.md), so one camera has at most 8 lenses.
constexpr std::size_t kMaxLenses = 8;
// SetOutputConfiguration takes at most 32 entries (sensors.md §2.4).
constexpr std::size_t kMaxImuOutputs = 32;

constexpr std::string_view kNoQuaternions =
    "quaternions are not accepted in the rig file; give the rotation as rpy_deg: [roll, pitch, yaw] in "
    "degrees, R = Rz(yaw) * Ry(pitch) * Rx(roll)";
constexpr std::string_view kDegreesOnly =
    "angles in the rig file are degrees; write rpy_deg: [roll, pitch, yaw], R = Rz(yaw) * Ry(pitch) * Rx(roll)";

// What must be distinct across the whole file, and values a later section is checked against.
struct LoadState {
  UniqueValues sensor_ids{"sensor id"};
  UniqueValues udp_ports{"UDP port"};
  UniqueValues can_ids{"CAN id"};
  std::optional<NodeReader> imu_output_rate;  // checked against time_server.imu_pulse_hz
};

std::string quoted(const std::string& text) { return "\"" + text + "\""; }

// Sensor ids name coordinate frames and output files (armap-decode writes <id>_NNNNNN.pcd), so
// they are unique rig-wide and made of characters that are safe in a file name and a frame name.
constexpr std::size_t kMaxIdLength = 32;

bool is_safe_id(const std::string& id) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (id.empty() || id.size() > kMaxIdLength || !letter(id[0])) return false;
  return std::all_of(id.begin(), id.end(),
                     [&](char c) { return letter(c) || (c >= '0' && c <= '9') || c == '_' || c == '-'; });
}

std::string read_sensor_id(const NodeReader& node, LoadState& state) {
  const std::string id = node.as_string();
  node.expect(is_safe_id(id),
              "an id of ASCII letters, digits, '_' and '-', starting with a letter, at most 32 characters "
              "(ids name frames and output files)");
  state.sensor_ids.claim(node, quoted(id));
  return id;
}

bool is_dotted_quad(const std::string& text) {
  int parts = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('.', pos), text.size());
    const std::string_view part = std::string_view(text).substr(pos, end - pos);
    // No leading zeros: inet_aton reads "010" as octal 8.
    if (part.empty() || part.size() > 3 || (part.size() > 1 && part[0] == '0')) return false;
    int value = 0;
    for (char c : part) {
      if (c < '0' || c > '9') return false;
      value = value * 10 + (c - '0');
    }
    if (value > 255) return false;
    ++parts;
    pos = end + 1;
  }
  return parts == 4;
}

std::string read_ipv4(const NodeReader& node) {
  constexpr std::string_view kExpected = "an IPv4 address as a dotted quad like 192.168.1.200";
  if (!node.present()) return {};
  if (!node.node().IsScalar() || !is_dotted_quad(node.node().Scalar())) node.fail(kExpected);
  return node.node().Scalar();
}

// The lidar sends from its address to the host's: both are one machine each, so neither may be
// 0.x.x.x ("this host", what a bind to any address uses), broadcast, multicast or reserved.
std::string read_host_ipv4(const NodeReader& node) {
  const std::string ip = read_ipv4(node);
  if (ip.empty()) return ip;
  const int first = std::stoi(ip.substr(0, ip.find('.')));
  node.expect(first != 0 && first < 224,
              "the unicast address of one machine (not 0.x.x.x, broadcast, multicast 224-239 or reserved 240-255)");
  return ip;
}

std::uint16_t read_udp_port(const NodeReader& node) { return static_cast<std::uint16_t>(node.as_int(1, 65535)); }

double read_positive(const NodeReader& node) {
  const double value = node.as_double();
  node.expect(value > 0.0, "a positive number");
  return value;
}

Pose3d read_pose(const NodeReader& node) {
  return node.as_map([](MapReader& m) {
    for (std::string_view key : {"quat", "quaternion", "q", "qxyzw", "qwxyz", "orientation"}) {
      m.forbid(key, kNoQuaternions);
    }
    for (std::string_view key : {"rpy", "rpy_rad"}) m.forbid(key, kDegreesOnly);
    const std::vector<double> xyz =
        m.required("xyz").as_numbers(3, -kMaxMountingOffsetM, kMaxMountingOffsetM, "numbers [x, y, z] in metres");
    // +-360 rather than +-180: a hand-written 270 deg yaw is unambiguous.
    const std::vector<double> rpy =
        m.required("rpy_deg").as_numbers(3, -360.0, 360.0, "angles [roll, pitch, yaw] in degrees");
    return Pose3d::from_xyz_rpy(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]), deg_to_rad(rpy[0]), deg_to_rad(rpy[1]),
                                deg_to_rad(rpy[2]));
  });
}

LidarConfig read_lidar(const NodeReader& node, LoadState& state) {
  return node.as_map([&](MapReader& m) {
    LidarConfig c;
    c.id = read_sensor_id(m.required("id"), state);
    c.model = m.required("model").as_one_of({"RS-16"});
    c.rpm = static_cast<int>(m.required("rpm").as_int_in({300, 600, 1200}));  // the RS-16's motor speeds
    c.return_mode = return_mode_from_string(m.required("return_mode").as_one_of({"strongest", "last", "dual"}))
                        .value_or(ReturnMode::kStrongest);
    c.lidar_ip = read_host_ipv4(m.required("lidar_ip"));
    const NodeReader host_ip = m.required("host_ip");
    c.host_ip = read_host_ipv4(host_ip);
    // A datagram from the host to itself would pass for the lidar's.
    host_ip.expect(c.host_ip != c.lidar_ip, "an address other than lidar_ip (" + c.lidar_ip + ")");

    const NodeReader msop = m.required("msop_port");
    c.msop_port = read_udp_port(msop);
    const NodeReader difop = m.required("difop_port");
    c.difop_port = read_udp_port(difop);
    // The drivers bind one socket per port; a shared port would mix MSOP and DIFOP datagrams.
    difop.expect(c.difop_port != c.msop_port, "a port other than msop_port (" + std::to_string(c.msop_port) + ")");
    state.udp_ports.claim(msop, std::to_string(c.msop_port));
    state.udp_ports.claim(difop, std::to_string(c.difop_port));

    c.range_min_m = m.required("range_min_m").as_double(0.0, kMaxLidarRangeM);
    const NodeReader range_max = m.required("range_max_m");
    c.range_max_m = range_max.as_double(0.0, kMaxLidarRangeM);
    range_max.expect(c.range_max_m > c.range_min_m,
                     "a number greater than range_min_m (" + detail::format_number(c.range_min_m) + ")");

    c.scan_cut_azimuth_rad = deg_to_rad(m.required("scan_cut_azimuth_deg").as_double(0.0, 360.0));
    const std::vector<double> vertical =
        m.required("nominal_vertical_angles_deg")
            .as_numbers(16, -kMaxVerticalAngleDeg, kMaxVerticalAngleDeg, "angles in degrees, one per laser");
    for (std::size_t i = 0; i < c.nominal_vertical_angles_rad.size(); ++i) {
      c.nominal_vertical_angles_rad[i] = deg_to_rad(vertical[i]);
    }
    c.T_base_lidar = read_pose(m.required("T_base_lidar"));
    return c;
  });
}

ImuOutput read_imu_output(const NodeReader& node, UniqueValues& data_ids) {
  return node.as_map([&](MapReader& m) {
    ImuOutput o;
    o.name = m.required("name").as_string();
    const NodeReader data_id = m.required("data_id");
    o.data_id = static_cast<std::uint16_t>(data_id.as_int(0, 0xFFFF, "a 16-bit data id (0x0000..0xFFFF)"));
    data_ids.claim(data_id, detail::format_hex(o.data_id, 4));
    // 0xFFFF asks for the output in every packet (sensors.md §2.4).
    o.rate_hz = static_cast<std::uint16_t>(
        m.required("rate_hz").as_int(1, 0xFFFF, "a rate in Hz in 1..65535 (65535 = every packet)"));
    return o;
  });
}

ImuSyncConfig read_imu_sync(const NodeReader& node) {
  return node.as_map([](MapReader& m) {
    ImuSyncConfig s;
    const NodeReader function = m.required("function");
    // People coming from the MTi-300 examples write start_sampling; the MTi-3 cannot do it.
    if (function.present() && !(function.node().IsScalar() && function.node().Scalar() == "send_latest")) {
      function.fail(
          "send_latest: the MTi-3 offers only SendLatest on In1 (start_sampling exists on the MTi-10/100/600 "
          "only; rig.md \"IMU behaviour\", sensors.md §2.5)");
    }
    s.function = "send_latest";
    s.line = m.required("line").as_one_of({"in1"});  // SYNC_IN, driven by the time server's pulse
    s.polarity = m.required("polarity").as_one_of({"rising", "falling", "both"});
    const NodeReader delay = m.required("delay_us");
    // SetSyncSettings counts the delay in 100 us units, 0..60000.
    s.delay_us = static_cast<std::uint32_t>(delay.as_int(0, 6'000'000));
    delay.expect(s.delay_us % 100 == 0, "a multiple of 100 us (the MTi counts the delay in 100 us units)");
    return s;
  });
}

ImuConfig read_imu(const NodeReader& node, LoadState& state) {
  return node.as_map([&](MapReader& m) {
    ImuConfig c;
    c.id = read_sensor_id(m.required("id"), state);
    c.model = m.required("model").as_one_of({"MTi-3"});
    c.device = m.required("device").as_string();
    // The MTi's SetBaudrate codes (sensors.md §2.3) from 9600 to 921600 bit/s.
    c.baud = static_cast<int>(
        m.required("baud").as_int_in({9600, 14400, 19200, 28800, 38400, 57600, 76800, 115200, 230400, 460800, 921600}));
    const NodeReader rate = m.required("output_rate_hz");
    c.output_rate_hz = static_cast<int>(rate.as_int(1, 1000));
    state.imu_output_rate = rate;
    UniqueValues data_ids("data id");
    for (const NodeReader& item : m.required("outputs").as_list(1, kMaxImuOutputs, "outputs")) {
      c.outputs.push_back(read_imu_output(item, data_ids));
    }
    c.sync = read_imu_sync(m.required("sync"));
    c.sample_time_fine_hz = static_cast<int>(m.required("sample_time_fine_hz").as_int(1, 1'000'000));
    c.T_base_imu = read_pose(m.required("T_base_imu"));
    return c;
  });
}

KannalaBrandt read_intrinsics(const NodeReader& node, int width, int height) {
  return node.as_map([&](MapReader& m) {
    KannalaBrandt k;
    k.fx = read_positive(m.required("fx"));
    k.fy = read_positive(m.required("fy"));
    const NodeReader cx = m.required("cx");
    k.cx = cx.as_double();
    cx.expect(k.cx > 0.0 && k.cx < width,
              "a principal point inside the image (0 < cx < " + std::to_string(width) + ")");
    const NodeReader cy = m.required("cy");
    k.cy = cy.as_double();
    cy.expect(k.cy > 0.0 && k.cy < height,
              "a principal point inside the image (0 < cy < " + std::to_string(height) + ")");
    // Distortion coefficients have either sign.
    k.k1 = m.required("k1").as_double();
    k.k2 = m.required("k2").as_double();
    k.k3 = m.required("k3").as_double();
    k.k4 = m.required("k4").as_double();
    return k;
  });
}

LensConfig read_lens(const NodeReader& node, LoadState& state) {
  return node.as_map([&](MapReader& m) {
    LensConfig c;
    c.id = read_sensor_id(m.required("id"), state);
    c.width = static_cast<int>(m.required("width").as_int(1, 65535, "a positive image width in pixels (1..65535)"));
    c.height = static_cast<int>(m.required("height").as_int(1, 65535, "a positive image height in pixels (1..65535)"));
    c.model = m.required("model").as_one_of({"kannala_brandt"});
    c.intrinsics = read_intrinsics(m.required("intrinsics"), c.width, c.height);
    c.T_base_cam = read_pose(m.required("T_base_cam"));
    return c;
  });
}

CameraConfig read_camera(const NodeReader& node, LoadState& state) {
  return node.as_map([&](MapReader& m) {
    CameraConfig c;
    c.id = read_sensor_id(m.required("id"), state);
    c.usb_vendor_id =
        static_cast<std::uint16_t>(m.required("usb_vendor_id").as_int(0, 0xFFFF, "a 16-bit USB id (0x0000..0xFFFF)"));
    c.usb_product_id =
        static_cast<std::uint16_t>(m.required("usb_product_id").as_int(0, 0xFFFF, "a 16-bit USB id (0x0000..0xFFFF)"));
    c.v4l2_device = m.required("v4l2_device").as_string();
    c.capture_timeout_ms = static_cast<int>(m.required("capture_timeout_ms").as_int(1, 600'000));
    if (const NodeReader backend = m.optional("backend"); backend.present()) {
      c.backend = backend.as_one_of({"v4l2", "directory"}) == "directory" ? CameraBackendKind::kDirectory
                                                                          : CameraBackendKind::kV4l2;
    }
    const NodeReader directory = m.optional("directory");
    if (directory.present()) c.directory = directory.as_string();
    if (c.backend == CameraBackendKind::kDirectory && !directory.present()) {
      m.required("directory");  // reported as missing: the directory backend needs its folder
    }
    for (const NodeReader& item :
         m.required("lenses").as_list(1, kMaxLenses, "lenses (the trigger's lens mask has 8 bits)")) {
      c.lenses.push_back(read_lens(item, state));
    }
    return c;
  });
}

std::uint16_t read_can_id(const NodeReader& node, LoadState& state) {
  // Classic CAN 2.0A: 11-bit identifiers (rig.md "Time server on CAN").
  const auto id = static_cast<std::uint16_t>(node.as_int(0, 0x7FF, "an 11-bit CAN id (0x000..0x7FF)"));
  state.can_ids.claim(node, detail::format_hex(id, 3));
  return id;
}

// sockaddr_un holds 108 bytes including the terminating NUL (an abstract '@name' needs no NUL).
std::string read_unix_address(const NodeReader& node) {
  const std::string address = node.as_string();
  node.expect(address.size() < 108, "a UNIX socket path or '@abstract' name shorter than 108 bytes");
  return address;
}

ThreadConfig read_thread(const NodeReader& node, const ThreadConfig& defaults) {
  if (!node.present()) return defaults;
  return node.as_map([&](MapReader& m) {
    ThreadConfig t = defaults;
    // SCHED_FIFO priorities are 1..99 (sched(7)); 0 asks for SCHED_OTHER.
    if (const NodeReader p = m.optional("rt_priority"); p.present()) {
      t.rt_priority = static_cast<int>(p.as_int(0, 99, "0 (SCHED_OTHER) or a SCHED_FIFO priority 1..99"));
    }
    if (const NodeReader cpus = m.optional("cpus"); cpus.present()) {
      t.cpus.clear();
      for (const NodeReader& cpu : cpus.as_list(0, 1024, "cpus")) {
        t.cpus.push_back(static_cast<int>(cpu.as_int(0, 1023, "a CPU number 0..1023")));
      }
    }
    return t;
  });
}

DaemonThreads read_threads(const NodeReader& node) {
  DaemonThreads t;
  if (!node.present()) return t;
  return node.as_map([&](MapReader& m) {
    t.lidar_receive = read_thread(m.optional("lidar_receive"), t.lidar_receive);
    t.can = read_thread(m.optional("can"), t.can);
    t.imu = read_thread(m.optional("imu"), t.imu);
    t.camera = read_thread(m.optional("camera"), t.camera);
    t.pipeline = read_thread(m.optional("pipeline"), t.pipeline);
    t.recorder = read_thread(m.optional("recorder"), t.recorder);
    t.dds = read_thread(m.optional("dds"), t.dds);
    return t;
  });
}

TimeServerConfig read_time_server(const NodeReader& node, LoadState& state) {
  return node.as_map([&](MapReader& m) {
    TimeServerConfig c;
    c.can_interface = m.required("can_interface").as_string();
    // The usual CiA bit rates; rig.md's bus runs at 500 kbit/s.
    c.bitrate = static_cast<int>(
        m.required("bitrate").as_int_in({10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000}));
    c.ids = m.required("ids").as_map([&](MapReader& ids) {
      TimeServerIds i;
      i.pps = read_can_id(ids.required("pps"), state);
      i.imu_pulse = read_can_id(ids.required("imu_pulse"), state);
      i.cam_fired = read_can_id(ids.required("cam_fired"), state);
      i.status = read_can_id(ids.required("status"), state);
      i.cam_trigger = read_can_id(ids.required("cam_trigger"), state);
      return i;
    });
    c.imu_pulse_hz = static_cast<int>(m.required("imu_pulse_hz").as_int(1, 1000));
    // The board fires within 5 ms of the trigger (rig.md "Time server on CAN").
    c.cam_fire_timeout_ms = static_cast<int>(m.required("cam_fire_timeout_ms").as_int(5, 10'000));
    if (const NodeReader transport = m.optional("transport"); transport.present()) {
      c.transport = transport.as_one_of({"socketcan", "unix"}) == "unix" ? CanTransportKind::kUnix
                                                                         : CanTransportKind::kSocketCan;
    }
    if (const NodeReader a = m.optional("unix_address"); a.present()) c.unix_address = read_unix_address(a);
    if (const NodeReader a = m.optional("unix_peer_address"); a.present()) c.unix_peer_address = read_unix_address(a);
    return c;
  });
}

DaemonConfig read_daemon(const NodeReader& node) {
  return node.as_map([](MapReader& m) {
    DaemonConfig c;
    c.bundle_root = m.required("bundle_root").as_string();
    c.udp_receive_buffer_bytes = static_cast<int>(m.required("udp_receive_buffer_bytes").as_int(65536, 1 << 30));
    c.dds_domain_id = static_cast<int>(m.required("dds_domain_id").as_int(0, 232));  // DDS's UDP port mapping
    const NodeReader status_rate = m.required("status_rate_hz");
    c.status_rate_hz = status_rate.as_double(0.0, 100.0);
    status_rate.expect(c.status_rate_hz > 0.0, "a rate in Hz in (0, 100]");
    c.watchdog_period_ms = static_cast<int>(m.required("watchdog_period_ms").as_int(1, 3'600'000));
    if (const NodeReader n = m.optional("dds_interface"); n.present()) c.dds_interface = n.as_string();
    if (const NodeReader n = m.optional("dds_security"); n.present()) c.dds_security = n.as_string();  // non-empty
    if (const NodeReader n = m.optional("lock_memory"); n.present()) c.lock_memory = n.as_bool();
    // 0 would fsync after every batch; an hour is the most a field session would risk.
    if (const NodeReader n = m.optional("fsync_period_ms"); n.present()) {
      c.fsync_period_ms = static_cast<int>(n.as_int(0, 3'600'000));
    }
    if (const NodeReader n = m.optional("min_free_disk_mb"); n.present()) {
      c.min_free_disk_mb = n.as_int(0, std::int64_t{1} << 40);
    }
    // The rings are sized from this: two lidars take ~2.4 MB/s, so 120 s is ~300 MB of RAM.
    if (const NodeReader n = m.optional("recorder_backlog_s"); n.present()) {
      c.recorder_backlog_s = n.as_double(0.5, 120.0);
    }
    c.threads = read_threads(m.optional("threads"));
    return c;
  });
}

RigConfig read_rig(const NodeReader& root) {
  if (!root.node().IsMap()) {
    const std::string expected =
        "a map of the rig sections (format_version, rig_name, lidars, imu, camera, "
        "time_server, daemon)";
    if (root.node().IsNull()) root.fail_message("expected " + expected + ", got an empty file");
    root.fail(expected);
  }
  LoadState state;
  RigConfig rig = root.as_map([&](MapReader& m) {
    RigConfig r;
    r.format_version =
        static_cast<int>(m.required("format_version").as_int(1, 1, "1 (the only format version this loader reads)"));
    r.rig_name = m.required("rig_name").as_string();
    for (const NodeReader& item : m.required("lidars").as_list(1, 8, "lidars")) {
      r.lidars.push_back(read_lidar(item, state));
    }
    r.imu = read_imu(m.required("imu"), state);
    r.camera = read_camera(m.required("camera"), state);
    r.time_server = read_time_server(m.required("time_server"), state);
    r.daemon = read_daemon(m.required("daemon"));
    return r;
  });
  // With SendLatest the MTi-3 sends one message per pulse, so the two rates are one quantity.
  if (state.imu_output_rate && rig.imu.output_rate_hz != rig.time_server.imu_pulse_hz) {
    state.imu_output_rate->fail(
        "the time server's pulse rate (time_server.imu_pulse_hz = " + std::to_string(rig.time_server.imu_pulse_hz) +
        "): with SendLatest the MTi-3 sends one message per pulse");
  }
  return rig;
}

}  // namespace

RigConfig parse_rig_config(const std::string& yaml_text, const std::string& source_name) {
  if (const auto bad = detail::first_invalid_utf8(yaml_text)) {
    throw RigConfigError(source_name + ":" + std::to_string(bad->line) + ": not UTF-8: byte " +
                         detail::format_hex(bad->byte, 2) + " at column " + std::to_string(bad->column) +
                         " (YAML files are UTF-8; save the rig file as UTF-8)");
  }
  detail::ReadContext context(source_name);
  const YAML::Node document = detail::parse_document(yaml_text, context);
  const int line = document.IsNull() ? 1 : std::max(document.Mark().line, 0) + 1;
  RigConfig rig = read_rig(NodeReader(document, "", line, context));
  rig.source_name = source_name;
  return rig;
}

RigConfig load_rig_config(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw RigConfigError(path + ": cannot read the rig file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw RigConfigError(path + ": cannot open the rig file: " + std::strerror(error));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw RigConfigError(path + ": cannot read the rig file: " + std::strerror(errno));
  return parse_rig_config(text.str(), path);
}

}  // namespace armap::config
