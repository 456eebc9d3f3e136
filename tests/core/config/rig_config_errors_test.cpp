// Every kind of mistake in a rig file gives "FILE:LINE: KEY: what was expected".
//
// Each test changes one thing in the real firmware_config/rig.yaml and checks the whole message,
// so the file, the line and the key path are all pinned down.
#include <algorithm>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include "armap/config/rig_config.hpp"
#include "rig_test_support.hpp"

namespace armap::config {
namespace {

using testing::at;
using testing::line_of;
using testing::parse_error;
using testing::real_rig_text;
using testing::replace_once;

// The real rig with `from` replaced by `to`, and the message parsing it gives.
struct Mutation {
  std::string text;
  std::string error;
};

Mutation mutate(const std::string& from, const std::string& to) {
  Mutation m;
  m.text = replace_once(real_rig_text(), from, to);
  m.error = parse_error(m.text);
  return m;
}

const std::string kSections =
    "expected a map of the rig sections (format_version, rig_name, lidars, imu, camera, time_server, daemon)";

TEST(RigConfigErrors, RealFileIsAccepted) { EXPECT_NO_THROW(parse_rig_config(real_rig_text(), "rig.yaml")); }

// ---- unknown keys -------------------------------------------------------------------------------

TEST(RigConfigErrors, UnknownTopLevelKeySuggestsNearest) {
  const Mutation m = mutate("rig_name: backpack-01", "rig_nmae: backpack-01");
  // rig_name is now missing too, but the typo is the useful message.
  EXPECT_EQ(m.error, at(line_of(m.text, "rig_nmae")) + "rig_nmae: unknown key, did you mean \"rig_name\"?");
}

TEST(RigConfigErrors, UnknownTopLevelKeyWithoutNearKeyListsKnownKeys) {
  const std::string text = real_rig_text() + "colour: blue\n";
  EXPECT_EQ(parse_error(text), at(line_of(text, "colour")) +
                                   "colour: unknown key (known keys here: format_version, rig_name, lidars, imu, "
                                   "camera, time_server, daemon)");
}

TEST(RigConfigErrors, UnknownNestedKeySuggestsNearest) {
  const Mutation m = mutate("msop_port: 6700", "msop_prot: 6700");
  EXPECT_EQ(m.error,
            at(line_of(m.text, "msop_prot")) + "lidars[1].msop_prot: unknown key, did you mean \"msop_port\"?");
}

TEST(RigConfigErrors, UnknownKeyDeepInsideImuSync) {
  const Mutation m = mutate("function: send_latest", "fucntion: send_latest");
  EXPECT_EQ(m.error, at(line_of(m.text, "fucntion")) + "imu.sync.fucntion: unknown key, did you mean \"function\"?");
}

TEST(RigConfigErrors, ExtraKeyInFlowMap) {
  const Mutation m = mutate("- {name: RateOfTurn, data_id: 0x8020, rate_hz: 100}",
                            "- {name: RateOfTurn, data_id: 0x8020, rate_hz: 100, coordinates: enu}");
  EXPECT_EQ(m.error, at(line_of(m.text, "coordinates: enu")) +
                         "imu.outputs[4].coordinates: unknown key (known keys here: name, data_id, rate_hz)");
}

TEST(RigConfigErrors, QuaternionIsRefusedWithAnExplanation) {
  const Mutation m = mutate("rpy_deg: [0.0, 25.0, 0.0]", "quat: [0.0, 0.2164396, 0.0, 0.976296]");
  EXPECT_EQ(m.error, at(line_of(m.text, "quat:")) +
                         "lidars[1].T_base_lidar.quat: quaternions are not accepted in the rig file; give the "
                         "rotation as rpy_deg: [roll, pitch, yaw] in degrees, R = Rz(yaw) * Ry(pitch) * Rx(roll)");
}

TEST(RigConfigErrors, RadiansKeyIsRefusedWithAnExplanation) {
  const Mutation m = mutate("rpy_deg: [0.0, 25.0, 0.0]", "rpy: [0.0, 0.436, 0.0]");
  EXPECT_EQ(m.error, at(line_of(m.text, "rpy:")) +
                         "lidars[1].T_base_lidar.rpy: angles in the rig file are degrees; write rpy_deg: [roll, "
                         "pitch, yaw], R = Rz(yaw) * Ry(pitch) * Rx(roll)");
}

TEST(RigConfigErrors, RepeatedKey) {
  const Mutation m = mutate("    rpm: 600\n    return_mode: strongest        #",
                            "    rpm: 600\n    rpm: 300\n    return_mode: strongest        #");
  EXPECT_EQ(m.error, at(line_of(m.text, "rpm: 300")) + "lidars[0].rpm: duplicate key (first given at line " +
                         std::to_string(line_of(m.text, "rpm: 300") - 1) + ")");
}

// ---- missing keys: reported at the line of the map that lacks them ------------------------------

TEST(RigConfigErrors, MissingNestedKey) {
  const Mutation m = mutate("    difop_port: 7789\n", "");
  EXPECT_EQ(m.error, at(line_of(m.text, "- id: lidar_t")) + "lidars[1].difop_port: missing key");
}

TEST(RigConfigErrors, MissingTopLevelSection) {
  const std::string text = real_rig_text();
  const std::string cut = text.substr(0, text.find("daemon:"));
  EXPECT_EQ(parse_error(cut), at(line_of(cut, "format_version")) + "daemon: missing key");
}

TEST(RigConfigErrors, MissingKeyInImuSync) {
  const Mutation m = mutate("    delay_us: 0\n", "");
  EXPECT_EQ(m.error, at(line_of(m.text, "function: send_latest")) + "imu.sync.delay_us: missing key");
}

TEST(RigConfigErrors, MissingKeyIsNotMistakenForATypoOfItsNeighbour) {
  // fx is missing and fy (edit distance 1) is present: fy is a known key, not a misspelt fx.
  const Mutation m = mutate(
      "{fx: 930.0, fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}\n"
      "      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 0.0]}",
      "{fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}\n"
      "      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 0.0]}");
  EXPECT_EQ(m.error, at(line_of(m.text, "{fy: 930.0")) + "camera.lenses[1].intrinsics.fx: missing key");
}

TEST(RigConfigErrors, MissingKeyWinsOverChecksThatDependOnIt) {
  // Without width the principal point check (0 < cx < width) cannot be judged; the missing key
  // is the error, not a bogus "cx outside the image".
  const Mutation m = mutate("    - id: cam0\n      width: 2304\n", "    - id: cam0\n");
  EXPECT_EQ(m.error, at(line_of(m.text, "- id: cam0")) + "camera.lenses[0].width: missing key");
}

TEST(RigConfigErrors, MisspeltKeyThatOtherChecksDependOn) {
  // The typo is noticed while the lens is still being read (by the cx check), so the message is
  // the missing key with the likely misspelling named.
  const Mutation m = mutate("    - id: cam0\n      width: 2304\n", "    - id: cam0\n      widht: 2304\n");
  EXPECT_EQ(m.error, at(line_of(m.text, "- id: cam0")) + "camera.lenses[0].width: missing key (is \"widht\" at line " +
                         std::to_string(line_of(m.text, "widht")) + " a misspelling?)");
}

TEST(RigConfigErrors, EmptyValueIsNotAValue) {
  const Mutation m =
      mutate("rpm: 600\n    return_mode: strongest        #", "rpm:\n    return_mode: strongest        #");
  EXPECT_EQ(m.error,
            at(line_of(m.text, "rpm:\n")) + "lidars[0].rpm: expected one of 300, 600, 1200, got an empty value");
}

TEST(RigConfigErrors, SecurityFolderMustBeNamed) {
  const Mutation m = mutate("  lock_memory: true ", "  dds_security: \"\"\n  lock_memory: true ");
  EXPECT_EQ(m.error, at(line_of(m.text, "dds_security: \"\"")) +
                         "daemon.dds_security: expected a non-empty string, got the quoted string \"\"");
  const RigConfig on = parse_rig_config(replace_once(real_rig_text(), "  lock_memory: true ",
                                                     "  dds_security: /etc/armap/dds/daemon\n  lock_memory: true "),
                                        "rig.yaml");
  EXPECT_EQ(on.daemon.dds_security, "/etc/armap/dds/daemon");
  EXPECT_EQ(parse_rig_config(emit_rig_yaml(on), "emitted").daemon.dds_security, "/etc/armap/dds/daemon");
  EXPECT_TRUE(parse_rig_config(real_rig_text(), "rig.yaml").daemon.dds_security.empty());
}

// ---- wrong types --------------------------------------------------------------------------------

TEST(RigConfigErrors, StringForInteger) {
  const Mutation m = mutate("msop_port: 6700", "msop_port: six");
  EXPECT_EQ(m.error, at(line_of(m.text, "msop_port: six")) +
                         "lidars[1].msop_port: expected an integer in 1..65535, got \"six\"");
}

TEST(RigConfigErrors, QuotedNumberIsAString) {
  const Mutation m = mutate("msop_port: 6700", "msop_port: \"6700\"");
  EXPECT_EQ(m.error, at(line_of(m.text, "msop_port: \"6700\"")) +
                         "lidars[1].msop_port: expected an integer in 1..65535, got the quoted string \"6700\"");
}

TEST(RigConfigErrors, MapForList) {
  const Mutation m = mutate(
      "nominal_vertical_angles_deg: [-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1]\n"
      "    T_base_lidar:\n      xyz: [0.05",
      "nominal_vertical_angles_deg: {laser0: -15}\n    T_base_lidar:\n      xyz: [0.05");
  EXPECT_EQ(m.error, at(line_of(m.text, "{laser0")) +
                         "lidars[0].nominal_vertical_angles_deg: expected a list of 16 angles in degrees, one per "
                         "laser, got a map");
}

TEST(RigConfigErrors, ListForScalar) {
  const Mutation m = mutate("baud: 115200", "baud: [115200]");
  EXPECT_EQ(m.error, at(line_of(m.text, "baud: [")) +
                         "imu.baud: expected one of 9600, 14400, 19200, 28800, 38400, 57600, 76800, 115200, "
                         "230400, 460800, 921600, got a list");
}

TEST(RigConfigErrors, ListForString) {
  const Mutation m = mutate("rig_name: backpack-01", "rig_name: [backpack, 01]");
  EXPECT_EQ(m.error, at(line_of(m.text, "rig_name")) + "rig_name: expected a non-empty string, got a list");
}

TEST(RigConfigErrors, ScalarForMap) {
  const Mutation m =
      mutate("  T_base_imu:\n    xyz: [0.0, 0.0, 0.0]\n    rpy_deg: [0.0, 0.0, 0.0]\n", "  T_base_imu: identity\n");
  EXPECT_EQ(m.error, at(line_of(m.text, "T_base_imu")) + "imu.T_base_imu: expected a map, got \"identity\"");
}

TEST(RigConfigErrors, LeadingZeroIntegerIsAmbiguous) {
  const Mutation m = mutate("delay_us: 0", "delay_us: 0100");
  EXPECT_EQ(m.error,
            at(line_of(m.text, "delay_us")) + "imu.sync.delay_us: expected an integer in 0..6000000, got \"0100\"");
}

// ---- out of range and enumerations ---------------------------------------------------------------

TEST(RigConfigErrors, PortOutOfRange) {
  const Mutation m = mutate("msop_port: 6700", "msop_port: 66000");
  EXPECT_EQ(m.error,
            at(line_of(m.text, "66000")) + "lidars[1].msop_port: expected an integer in 1..65535, got \"66000\"");
}

TEST(RigConfigErrors, VerticalAngleOutOfRange) {
  const Mutation m = mutate(
      "nominal_vertical_angles_deg: [-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1]\n"
      "    T_base_lidar:\n      xyz: [0.12",
      "nominal_vertical_angles_deg: [-15, -13, -11, -45, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1]\n"
      "    T_base_lidar:\n      xyz: [0.12");
  EXPECT_EQ(m.error, at(line_of(m.text, "-45")) +
                         "lidars[1].nominal_vertical_angles_deg[3]: expected a number in -30..30, got \"-45\"");
}

TEST(RigConfigErrors, FifteenVerticalAngles) {
  const Mutation m = mutate(
      "nominal_vertical_angles_deg: [-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1]\n"
      "    T_base_lidar:\n      xyz: [0.12",
      "nominal_vertical_angles_deg: [-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3]\n"
      "    T_base_lidar:\n      xyz: [0.12");
  EXPECT_EQ(m.error, at(line_of(m.text, "5, 3]")) +
                         "lidars[1].nominal_vertical_angles_deg: expected a list of 16 angles in degrees, one per "
                         "laser, got 15 items");
}

TEST(RigConfigErrors, TwoNumberTranslation) {
  const Mutation m = mutate("xyz: [0.12, 0.0, 0.20]", "xyz: [0.12, 0.20]");
  EXPECT_EQ(m.error, at(line_of(m.text, "xyz: [0.12, 0.20]")) +
                         "lidars[1].T_base_lidar.xyz: expected a list of 3 numbers [x, y, z] in metres, got 2 items");
}

TEST(RigConfigErrors, RpmNotAMotorSpeed) {
  const Mutation m = mutate("    rpm: 600\n    return_mode: strongest\n", "    rpm: 900\n    return_mode: strongest\n");
  EXPECT_EQ(m.error, at(line_of(m.text, "rpm: 900")) + "lidars[1].rpm: expected one of 300, 600, 1200, got \"900\"");
}

TEST(RigConfigErrors, UnknownReturnMode) {
  const Mutation m = mutate("    return_mode: strongest\n", "    return_mode: first\n");
  EXPECT_EQ(m.error, at(line_of(m.text, "return_mode: first")) +
                         "lidars[1].return_mode: expected one of strongest | last | dual, got \"first\"");
}

TEST(RigConfigErrors, RangeMinNotBelowRangeMax) {
  const Mutation m = mutate("    range_min_m: 0.4\n    range_max_m: 150.0\n    scan_cut_azimuth_deg: 0.0     #",
                            "    range_min_m: 0.4\n    range_max_m: 0.3\n    scan_cut_azimuth_deg: 0.0     #");
  EXPECT_EQ(m.error, at(line_of(m.text, "range_max_m: 0.3")) +
                         "lidars[0].range_max_m: expected a number greater than range_min_m (0.4), got \"0.3\"");
}

TEST(RigConfigErrors, BaudTheMtiDoesNotOffer) {
  const Mutation m = mutate("baud: 115200", "baud: 100000");
  EXPECT_EQ(m.error, at(line_of(m.text, "baud")) +
                         "imu.baud: expected one of 9600, 14400, 19200, 28800, 38400, 57600, 76800, 115200, "
                         "230400, 460800, 921600, got \"100000\"");
}

TEST(RigConfigErrors, StartSamplingExplainsTheMti3) {
  const Mutation m = mutate("function: send_latest", "function: start_sampling");
  EXPECT_EQ(m.error, at(line_of(m.text, "start_sampling")) +
                         "imu.sync.function: expected send_latest: the MTi-3 offers only SendLatest on In1 "
                         "(start_sampling exists on the MTi-10/100/600 only; rig.md \"IMU behaviour\", sensors.md "
                         "§2.5), got \"start_sampling\"");
}

TEST(RigConfigErrors, SyncDelayNotInMtiUnits) {
  const Mutation m = mutate("delay_us: 0", "delay_us: 150");
  EXPECT_EQ(m.error, at(line_of(m.text, "delay_us")) +
                         "imu.sync.delay_us: expected a multiple of 100 us (the MTi counts the delay in 100 us "
                         "units), got \"150\"");
}

TEST(RigConfigErrors, ImuRateMustMatchThePulse) {
  const Mutation m = mutate("output_rate_hz: 100", "output_rate_hz: 200");
  EXPECT_EQ(m.error, at(line_of(m.text, "output_rate_hz")) +
                         "imu.output_rate_hz: expected the time server's pulse rate (time_server.imu_pulse_hz = "
                         "100): with SendLatest the MTi-3 sends one message per pulse, got \"200\"");
}

TEST(RigConfigErrors, NonPositiveFocalLength) {
  const Mutation m = mutate(
      "{fx: 930.0, fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}\n"
      "      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 90.0]}",
      "{fx: 930.0, fy: -930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}\n"
      "      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 90.0]}");
  EXPECT_EQ(m.error, at(line_of(m.text, "fy: -930.0")) +
                         "camera.lenses[2].intrinsics.fy: expected a positive number, got \"-930.0\"");
}

TEST(RigConfigErrors, PrincipalPointOutsideTheImage) {
  const Mutation m = mutate(
      "{fx: 930.0, fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}\n"
      "      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 180.0]}",
      "{fx: 930.0, fy: 930.0, cx: 1152.0, cy: 3920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}\n"
      "      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 180.0]}");
  EXPECT_EQ(m.error, at(line_of(m.text, "cy: 3920.0")) +
                         "camera.lenses[3].intrinsics.cy: expected a principal point inside the image (0 < cy < "
                         "3840), got \"3920.0\"");
}

TEST(RigConfigErrors, ZeroImageWidth) {
  const Mutation m = mutate("    - id: cam1\n      width: 2304\n", "    - id: cam1\n      width: 0\n");
  EXPECT_EQ(m.error, at(line_of(m.text, "width: 0")) +
                         "camera.lenses[1].width: expected a positive image width in pixels (1..65535), got \"0\"");
}

TEST(RigConfigErrors, CanIdBeyondElevenBits) {
  const Mutation m = mutate("cam_trigger: 0x090", "cam_trigger: 0x890");
  EXPECT_EQ(m.error, at(line_of(m.text, "cam_trigger")) +
                         "time_server.ids.cam_trigger: expected an 11-bit CAN id (0x000..0x7FF), got \"0x890\"");
}

TEST(RigConfigErrors, UnknownLidarModel) {
  const Mutation m = mutate("    model: RS-16\n    rpm: 600\n    return_mode: strongest        #",
                            "    model: RS-32\n    rpm: 600\n    return_mode: strongest        #");
  EXPECT_EQ(m.error, at(line_of(m.text, "RS-32")) + "lidars[0].model: expected RS-16, got \"RS-32\"");
}

TEST(RigConfigErrors, WrongFormatVersion) {
  const Mutation m = mutate("format_version: 1", "format_version: 2");
  EXPECT_EQ(m.error, at(line_of(m.text, "format_version")) +
                         "format_version: expected 1 (the only format version this loader reads), got \"2\"");
}

// ---- IP addresses ---------------------------------------------------------------------------------

TEST(RigConfigErrors, BadIpAddresses) {
  for (const std::string bad :
       {"192.168.1", "192.168.1.256", "192.168.01.1", "192.168.1.1.5", "lidar.local", "192.168..1"}) {
    SCOPED_TRACE(bad);
    const Mutation m = mutate("lidar_ip: 192.168.1.201", "lidar_ip: " + bad);
    EXPECT_EQ(m.error, at(line_of(m.text, "lidar_ip: " + bad + "\n")) +
                           "lidars[1].lidar_ip: expected an IPv4 address as a dotted quad like 192.168.1.200, got \"" +
                           bad + "\"");
  }
}

// The lidar sends to the host: both must be one machine each, and not the same one.
TEST(RigConfigErrors, LidarAndHostAddressesMustBeTwoMachines) {
  const std::string unicast =
      "the unicast address of one machine (not 0.x.x.x, broadcast, multicast 224-239 or reserved 240-255)";
  for (const std::string bad : {"0.0.0.0", "0.1.2.3", "224.0.0.1", "239.255.255.250", "255.255.255.255"}) {
    SCOPED_TRACE(bad);
    const Mutation m = mutate("lidar_ip: 192.168.1.201", "lidar_ip: " + bad);
    EXPECT_EQ(m.error,
              at(line_of(m.text, "lidar_ip: " + bad + "\n")) + "lidars[1].lidar_ip: expected " + unicast + ", got \"" + bad + "\"");
  }
  const Mutation same = mutate("lidar_ip: 192.168.1.201", "lidar_ip: 192.168.1.102");
  EXPECT_EQ(same.error, at(line_of(same.text, "lidar_ip: 192.168.1.102\n") + 1) +
                            "lidars[1].host_ip: expected an address other than lidar_ip (192.168.1.102), got "
                            "\"192.168.1.102\"");
}

// Ids name frames and files (armap-decode writes <id>_NNNNNN.pcd into -o): only a safe charset.
TEST(RigConfigErrors, SensorIdsAreSafeNames) {
  const std::string expected =
      "expected an id of ASCII letters, digits, '_' and '-', starting with a letter, at most 32 characters (ids name "
      "frames and output files), got ";
  for (const std::string& bad : std::vector<std::string>{"../../x", "lidar/t", "..", "lidar.t", "_lidar", "1lidar", "l\u00EDdar",
                                "lidar\\t", "\"lidar t\"", std::string(33, 'a')}) {
    SCOPED_TRACE(bad);
    const Mutation m = mutate("- id: lidar_t", "- id: " + bad);
    EXPECT_EQ(m.error.substr(0, m.error.find("got ") + 4),
              at(line_of(m.text, "- id: " + bad + "\n")) + "lidars[1].id: " + expected) << m.error;
  }
  const Mutation lens = mutate("- id: cam2", "- id: cam/2");
  EXPECT_EQ(lens.error, at(line_of(lens.text, "- id: cam/2")) + "camera.lenses[2].id: " + expected + "\"cam/2\"");
  EXPECT_NO_THROW(parse_rig_config(replace_once(real_rig_text(), "- id: lidar_t", "- id: Lidar-T_2"), "rig.yaml"));
}

// YAML is UTF-8; a rig saved as Latin-1 is refused at load with its line, not later with a bare
// JSON error when the rig is copied into a manifest.
TEST(RigConfigErrors, NotUtf8IsRefusedWithItsLine) {
  const Mutation latin1 = mutate("rig_name: backpack-01", "rig_name: backpack-\xE9t\xE9");
  EXPECT_EQ(latin1.error, at(line_of(latin1.text, "rig_name: ")) +
                              "not UTF-8: byte 0xE9 at column 20 (YAML files are UTF-8; save the rig file as UTF-8)");
  // Overlong, surrogate, beyond U+10FFFF, a lone continuation byte, cut at the end of the file.
  for (const std::string bad : {"\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\x80", "\xE2\x82"}) {
    const std::string text = real_rig_text() + "# " + bad;
    EXPECT_NE(parse_error(text).find(at(line_of(text, "# " + bad)) + "not UTF-8: byte "), std::string::npos);
  }
  // Real UTF-8 stays welcome (rig.yaml itself has a µ in a comment).
  EXPECT_NO_THROW(parse_rig_config(replace_once(real_rig_text(), "rig_name: backpack-01", "rig_name: rücken-01"),
                                   "rig.yaml"));
}

// ---- duplicates -----------------------------------------------------------------------------------

TEST(RigConfigErrors, DuplicateLidarId) {
  const Mutation m = mutate("- id: lidar_t", "- id: lidar_h");
  EXPECT_EQ(m.error,
            at(line_of(m.text, "- id: lidar_h\n    model: RS-16\n    rpm: 600\n    return_mode: strongest\n")) +
                "lidars[1].id: expected a unique sensor id, but \"lidar_h\" is already used by lidars[0].id "
                "at line " +
                std::to_string(line_of(real_rig_text(), "- id: lidar_h")));
}

TEST(RigConfigErrors, LensIdThatIsALidarId) {
  const Mutation m = mutate("- id: cam2", "- id: lidar_t");
  EXPECT_EQ(m.error, at(line_of(m.text, "    - id: lidar_t")) +
                         "camera.lenses[2].id: expected a unique sensor id, but \"lidar_t\" is already used by "
                         "lidars[1].id at line " +
                         std::to_string(line_of(m.text, "  - id: lidar_t\n    model")));
}

TEST(RigConfigErrors, TwoLidarsOnOnePort) {
  const Mutation m = mutate("msop_port: 6700", "msop_port: 6699");
  EXPECT_EQ(m.error, at(line_of(m.text, "msop_port: 6699\n")) +
                         "lidars[1].msop_port: expected a unique UDP port, but 6699 is already used by "
                         "lidars[0].msop_port at line " +
                         std::to_string(line_of(m.text, "msop_port: 6699               #")));
}

TEST(RigConfigErrors, DifopOfOneLidarOnMsopOfTheOther) {
  const Mutation m = mutate("difop_port: 7789", "difop_port: 6699");
  EXPECT_EQ(m.error, at(line_of(m.text, "difop_port: 6699")) +
                         "lidars[1].difop_port: expected a unique UDP port, but 6699 is already used by "
                         "lidars[0].msop_port at line " +
                         std::to_string(line_of(m.text, "msop_port: 6699")));
}

TEST(RigConfigErrors, MsopEqualsDifop) {
  const Mutation m = mutate("difop_port: 7788", "difop_port: 6699");
  EXPECT_EQ(m.error, at(line_of(m.text, "difop_port: 6699")) +
                         "lidars[0].difop_port: expected a port other than msop_port (6699), got \"6699\"");
}

TEST(RigConfigErrors, DuplicateCanId) {
  const Mutation m = mutate("status: 0x083", "status: 0x080");
  EXPECT_EQ(m.error, at(line_of(m.text, "status: 0x080")) +
                         "time_server.ids.status: expected a unique CAN id, but 0x080 is already used by "
                         "time_server.ids.pps at line " +
                         std::to_string(line_of(m.text, "pps: 0x080")));
}

TEST(RigConfigErrors, DuplicateImuDataId) {
  const Mutation m = mutate("{name: Acceleration, data_id: 0x4020", "{name: Acceleration, data_id: 0x2010");
  EXPECT_EQ(m.error, at(line_of(m.text, "Acceleration")) +
                         "imu.outputs[3].data_id: expected a unique data id, but 0x2010 is already used by "
                         "imu.outputs[2].data_id at line " +
                         std::to_string(line_of(m.text, "Quaternion")));
}

// ---- hex ------------------------------------------------------------------------------------------

TEST(RigConfigErrors, BadHexCanId) {
  const Mutation m = mutate("pps: 0x080", "pps: 0x08G");
  EXPECT_EQ(m.error, at(line_of(m.text, "0x08G")) +
                         "time_server.ids.pps: expected an 11-bit CAN id (0x000..0x7FF), got \"0x08G\"");
}

TEST(RigConfigErrors, BadHexUsbId) {
  const Mutation m = mutate("usb_vendor_id: 0x2e1a", "usb_vendor_id: 0x");
  EXPECT_EQ(m.error, at(line_of(m.text, "usb_vendor_id")) +
                         "camera.usb_vendor_id: expected a 16-bit USB id (0x0000..0xFFFF), got \"0x\"");
}

TEST(RigConfigErrors, HexDataIdTooWide) {
  const Mutation m = mutate("data_id: 0xE020", "data_id: 0x1E020");
  EXPECT_EQ(m.error, at(line_of(m.text, "0x1E020")) +
                         "imu.outputs[5].data_id: expected a 16-bit data id (0x0000..0xFFFF), got \"0x1E020\"");
}

TEST(RigConfigErrors, DecimalCanIdIsAcceptedToo) {
  const RigConfig rig = parse_rig_config(replace_once(real_rig_text(), "pps: 0x080", "pps: 128"), "rig.yaml");
  EXPECT_EQ(rig.time_server.ids.pps, 0x080);
}

// ---- whole-file problems --------------------------------------------------------------------------

TEST(RigConfigErrors, YamlSyntaxError) {
  // An unclosed flow list: yaml-cpp notices at the next line's "rpy_deg:" and reports it there.
  const Mutation m = mutate("xyz: [0.12, 0.0, 0.20]", "xyz: [0.12, 0.0, 0.20");
  EXPECT_EQ(m.error, at(line_of(m.text, "xyz: [0.12, 0.0, 0.20\n") + 1) +
                         "YAML syntax error: end of sequence flow not found (column 14)");
}

TEST(RigConfigErrors, YamlIndentationError) {
  const Mutation m = mutate("  bitrate: 500000", "   bitrate: 500000");
  EXPECT_EQ(m.error.rfind(at(line_of(m.text, "   bitrate")) + "YAML syntax error: ", 0), 0u) << m.error;
}

TEST(RigConfigErrors, EmptyFile) {
  EXPECT_EQ(parse_error(""), at(1) + "(top level): " + kSections + ", got an empty file");
  EXPECT_EQ(parse_error("# only a comment\n\n"), at(1) + "(top level): " + kSections + ", got an empty file");
}

TEST(RigConfigErrors, FileThatIsAList) {
  EXPECT_EQ(parse_error("# a list\n- format_version: 1\n- rig_name: x\n"),
            at(2) + "(top level): " + kSections + ", got a list");
}

TEST(RigConfigErrors, FileThatIsAScalar) {
  EXPECT_EQ(parse_error("rig.yaml\n"), at(1) + "(top level): " + kSections + ", got \"rig.yaml\"");
}

TEST(RigConfigErrors, SecondYamlDocument) {
  const std::string text = real_rig_text() + "---\nformat_version: 1\n";
  EXPECT_EQ(parse_error(text),
            at(line_of(text, "---") + 1) + "(top level): expected one YAML document, got a second one here");
}

// Robustness: deleting any one line or cutting the file anywhere never crashes or escapes as
// another exception type, and every message starts with a line inside the file.
void expect_positioned_error_or_accept(const std::string& text, const std::string& what) {
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
  try {
    parse_rig_config(text, "rig.yaml");
  } catch (const RigConfigError& e) {
    const std::string message = e.what();
    ASSERT_EQ(message.rfind("rig.yaml:", 0), 0u) << what << ": " << message;
    const int line = std::stoi(message.substr(9));
    EXPECT_GE(line, 1) << what << ": " << message;
    EXPECT_LE(line, lines) << what << ": " << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": escaped as " << typeid(e).name() << ": " << e.what();
  }
}

TEST(RigConfigErrors, EveryLineDeletedOrCutGivesAPositionedError) {
  const std::string text = real_rig_text();
  std::vector<std::size_t> starts = {0};
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') starts.push_back(i + 1);
  }
  for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
    const std::string deleted = text.substr(0, starts[k]) + text.substr(starts[k + 1]);
    expect_positioned_error_or_accept(deleted, "without line " + std::to_string(k + 1));
    expect_positioned_error_or_accept(text.substr(0, starts[k]), "cut before line " + std::to_string(k + 1));
  }
}

TEST(RigConfigErrors, SourceNameIsUsedInMessages) {
  try {
    parse_rig_config("", "manifest.json (rig_yaml)");
    FAIL() << "accepted";
  } catch (const RigConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("manifest.json (rig_yaml):1: ", 0), 0u) << e.what();
  }
}

// The daemon's optional keys are checked like the required ones when present.
TEST(RigConfigErrors, DaemonThreadPriorityOutOfRange) {
  const Mutation m = mutate("pipeline: {rt_priority: 0, cpus: []}", "pipeline: {rt_priority: 150, cpus: []}");
  EXPECT_EQ(m.error, at(line_of(m.text, "pipeline:")) +
                         "daemon.threads.pipeline.rt_priority: expected 0 (SCHED_OTHER) or a SCHED_FIFO priority "
                         "1..99, got \"150\"");
}

TEST(RigConfigErrors, LockMemoryMustBeABoolean) {
  const Mutation m = mutate("lock_memory: true", "lock_memory: yes");
  EXPECT_EQ(m.error, at(line_of(m.text, "lock_memory")) + "daemon.lock_memory: expected true or false, got \"yes\"");
}

TEST(RigConfigErrors, UnknownCanTransport) {
  const Mutation m = mutate("transport: socketcan", "transport: slcan");
  EXPECT_NE(m.error.find("time_server.transport: expected one of"), std::string::npos) << m.error;
}

TEST(RigConfigErrors, DirectoryCameraNeedsItsFolder) {
  const Mutation m = mutate("backend: v4l2", "backend: directory");
  EXPECT_NE(m.error.find("camera.directory: missing key"), std::string::npos) << m.error;
}

TEST(RigConfigErrors, OptionalDaemonKeysMayBeLeftOut) {
  std::string text = real_rig_text();
  const std::size_t threads = text.find("  threads:");
  ASSERT_NE(threads, std::string::npos);
  text.erase(threads);  // the daemon section's end: threads is its last key
  const RigConfig rig = parse_rig_config(text, "rig.yaml");
  EXPECT_EQ(rig.daemon.threads.lidar_receive.rt_priority, 60);
  EXPECT_TRUE(rig.daemon.threads.pipeline.cpus.empty());
}

}  // namespace
}  // namespace armap::config
