// emit_rig_yaml(): writes a RigConfig in the schema parse_rig_config() reads.
//
// The text is written by hand rather than through YAML::Emitter so the layout matches
// firmware_config/rig.yaml (flow lists for vectors, hex CAN and data ids, one key per line) and a
// diff against the hand-written file stays readable. Numbers go through scalar_text, whose
// formatting is exact: every double reads back to the same bits, angles included (see
// format_degrees), so emit -> parse reproduces the config.
#include <array>
#include <sstream>

#include "armap/config/rig_config.hpp"
#include "scalar_text.hpp"

namespace armap::config {
namespace {

using detail::format_degrees;
using detail::format_double;
using detail::format_hex;
using detail::format_string;

class Writer {
 public:
  // "key: value" at `indent` spaces.
  void key(int indent, std::string_view name, std::string_view value) {
    pad(indent);
    out_ << name << ": " << value << '\n';
  }
  // "key:" opening a nested map or list.
  void open(int indent, std::string_view name) {
    pad(indent);
    out_ << name << ":\n";
  }
  // The first key of a list item: "- key: value", with the dash two columns left of the keys.
  void item(int indent, std::string_view name, std::string_view value) {
    pad(indent - 2);
    out_ << "- " << name << ": " << value << '\n';
  }
  void text(std::string_view line) { out_ << line << '\n'; }
  std::string str() const { return out_.str(); }

 private:
  void pad(int indent) { out_ << std::string(static_cast<std::size_t>(indent), ' '); }
  std::ostringstream out_;
};

template <class Range, class Format>
std::string flow_list(const Range& values, Format format) {
  std::string out = "[";
  for (const auto& v : values) {
    if (out.size() > 1) out += ", ";
    out += format(v);
  }
  return out + "]";
}

void write_pose(Writer& w, int indent, std::string_view name, const Pose3d& pose) {
  const Eigen::Vector3d& t = pose.translation();
  const Eigen::Vector3d rpy = pose.rpy();
  w.open(indent, name);
  w.key(indent + 2, "xyz", flow_list(std::array<double, 3>{t.x(), t.y(), t.z()}, format_double));
  w.key(indent + 2, "rpy_deg", flow_list(std::array<double, 3>{rpy.x(), rpy.y(), rpy.z()}, format_degrees));
}

void write_lidar(Writer& w, const LidarConfig& c) {
  constexpr int kIndent = 4;
  w.item(kIndent, "id", format_string(c.id));
  w.key(kIndent, "model", format_string(c.model));
  w.key(kIndent, "rpm", std::to_string(c.rpm));
  w.key(kIndent, "return_mode", to_string(c.return_mode));
  w.key(kIndent, "lidar_ip", format_string(c.lidar_ip));
  w.key(kIndent, "host_ip", format_string(c.host_ip));
  w.key(kIndent, "msop_port", std::to_string(c.msop_port));
  w.key(kIndent, "difop_port", std::to_string(c.difop_port));
  w.key(kIndent, "range_min_m", format_double(c.range_min_m));
  w.key(kIndent, "range_max_m", format_double(c.range_max_m));
  w.key(kIndent, "scan_cut_azimuth_deg", format_degrees(c.scan_cut_azimuth_rad));
  w.key(kIndent, "nominal_vertical_angles_deg", flow_list(c.nominal_vertical_angles_rad, format_degrees));
  write_pose(w, kIndent, "T_base_lidar", c.T_base_lidar);
}

void write_imu(Writer& w, const ImuConfig& c) {
  w.open(0, "imu");
  w.key(2, "id", format_string(c.id));
  w.key(2, "model", format_string(c.model));
  w.key(2, "device", format_string(c.device));
  w.key(2, "baud", std::to_string(c.baud));
  w.key(2, "output_rate_hz", std::to_string(c.output_rate_hz));
  w.open(2, "outputs");
  for (const ImuOutput& o : c.outputs) {
    w.text("    - {name: " + format_string(o.name) + ", data_id: " + format_hex(o.data_id, 4) +
           ", rate_hz: " + std::to_string(o.rate_hz) + "}");
  }
  w.open(2, "sync");
  w.key(4, "function", format_string(c.sync.function));
  w.key(4, "line", format_string(c.sync.line));
  w.key(4, "polarity", format_string(c.sync.polarity));
  w.key(4, "delay_us", std::to_string(c.sync.delay_us));
  w.key(2, "sample_time_fine_hz", std::to_string(c.sample_time_fine_hz));
  write_pose(w, 2, "T_base_imu", c.T_base_imu);
}

void write_lens(Writer& w, const LensConfig& c) {
  constexpr int kIndent = 6;
  const KannalaBrandt& k = c.intrinsics;
  w.item(kIndent, "id", format_string(c.id));
  w.key(kIndent, "width", std::to_string(c.width));
  w.key(kIndent, "height", std::to_string(c.height));
  w.key(kIndent, "model", format_string(c.model));
  w.key(kIndent, "intrinsics",
        "{fx: " + format_double(k.fx) + ", fy: " + format_double(k.fy) + ", cx: " + format_double(k.cx) +
            ", cy: " + format_double(k.cy) + ", k1: " + format_double(k.k1) + ", k2: " + format_double(k.k2) +
            ", k3: " + format_double(k.k3) + ", k4: " + format_double(k.k4) + "}");
  write_pose(w, kIndent, "T_base_cam", c.T_base_cam);
}

void write_camera(Writer& w, const CameraConfig& c) {
  w.open(0, "camera");
  w.key(2, "id", format_string(c.id));
  // lsusb spells USB ids in lower-case hex.
  w.key(2, "usb_vendor_id", format_hex(c.usb_vendor_id, 4, false));
  w.key(2, "usb_product_id", format_hex(c.usb_product_id, 4, false));
  w.key(2, "v4l2_device", format_string(c.v4l2_device));
  w.key(2, "capture_timeout_ms", std::to_string(c.capture_timeout_ms));
  w.key(2, "backend", to_string(c.backend));
  if (!c.directory.empty()) w.key(2, "directory", format_string(c.directory));
  w.open(2, "lenses");
  for (const LensConfig& lens : c.lenses) write_lens(w, lens);
}

void write_time_server(Writer& w, const TimeServerConfig& c) {
  w.open(0, "time_server");
  w.key(2, "can_interface", format_string(c.can_interface));
  w.key(2, "bitrate", std::to_string(c.bitrate));
  w.open(2, "ids");
  w.key(4, "pps", format_hex(c.ids.pps, 3));
  w.key(4, "imu_pulse", format_hex(c.ids.imu_pulse, 3));
  w.key(4, "cam_fired", format_hex(c.ids.cam_fired, 3));
  w.key(4, "status", format_hex(c.ids.status, 3));
  w.key(4, "cam_trigger", format_hex(c.ids.cam_trigger, 3));
  w.key(2, "imu_pulse_hz", std::to_string(c.imu_pulse_hz));
  w.key(2, "cam_fire_timeout_ms", std::to_string(c.cam_fire_timeout_ms));
  w.key(2, "transport", to_string(c.transport));
  w.key(2, "unix_address", format_string(c.unix_address));
  w.key(2, "unix_peer_address", format_string(c.unix_peer_address));
}

void write_thread(Writer& w, std::string_view name, const ThreadConfig& t) {
  std::string cpus = flow_list(t.cpus, [](int cpu) { return std::to_string(cpu); });
  w.key(4, name, "{rt_priority: " + std::to_string(t.rt_priority) + ", cpus: " + cpus + "}");
}

void write_daemon(Writer& w, const DaemonConfig& c) {
  w.open(0, "daemon");
  w.key(2, "bundle_root", format_string(c.bundle_root));
  w.key(2, "udp_receive_buffer_bytes", std::to_string(c.udp_receive_buffer_bytes));
  w.key(2, "dds_domain_id", std::to_string(c.dds_domain_id));
  w.key(2, "status_rate_hz", format_double(c.status_rate_hz));
  w.key(2, "watchdog_period_ms", std::to_string(c.watchdog_period_ms));
  if (!c.dds_interface.empty()) w.key(2, "dds_interface", format_string(c.dds_interface));
  if (!c.dds_security.empty()) w.key(2, "dds_security", format_string(c.dds_security));
  w.key(2, "lock_memory", c.lock_memory ? "true" : "false");
  w.key(2, "fsync_period_ms", std::to_string(c.fsync_period_ms));
  w.key(2, "min_free_disk_mb", std::to_string(c.min_free_disk_mb));
  w.key(2, "recorder_backlog_s", format_double(c.recorder_backlog_s));
  w.open(2, "threads");
  write_thread(w, "lidar_receive", c.threads.lidar_receive);
  write_thread(w, "can", c.threads.can);
  write_thread(w, "imu", c.threads.imu);
  write_thread(w, "camera", c.threads.camera);
  write_thread(w, "pipeline", c.threads.pipeline);
  write_thread(w, "recorder", c.threads.recorder);
  write_thread(w, "dds", c.threads.dds);
}

}  // namespace

std::string emit_rig_yaml(const RigConfig& rig) {
  Writer w;
  w.text("# armap rig file, written by emit_rig_yaml() in the schema of firmware_config/rig.yaml.");
  w.text("# Metres, degrees, Hz, us. Poses are T_base_sensor; rpy_deg: R = Rz(yaw) * Ry(pitch) * Rx(roll).");
  w.key(0, "format_version", std::to_string(rig.format_version));
  w.key(0, "rig_name", format_string(rig.rig_name));
  w.text("");
  w.open(0, "lidars");
  for (const LidarConfig& lidar : rig.lidars) write_lidar(w, lidar);
  w.text("");
  write_imu(w, rig.imu);
  w.text("");
  write_camera(w, rig.camera);
  w.text("");
  write_time_server(w, rig.time_server);
  w.text("");
  write_daemon(w, rig.daemon);
  return w.str();
}

}  // namespace armap::config
