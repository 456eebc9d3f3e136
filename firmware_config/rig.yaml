# The backpack rig of ../shared/spec/rig.md (the hardware contract), as every armap program reads it.
# Units: metres, degrees for the human-edited angles below (converted to radians on load), Hz, µs.
# Poses are T_base_sensor: they map points of the sensor frame into `base` (= the IMU frame,
# x forward, y left, z up). rpy_deg: R = Rz(yaw) * Ry(pitch) * Rx(roll).
# The loader rejects unknown keys, missing keys, wrong types and out-of-range values. The file is
# UTF-8; ids are letters, digits, '_' and '-' (they name frames and output files).
format_version: 1
rig_name: backpack-01

lidars:
  - id: lidar_h
    model: RS-16
    rpm: 600
    return_mode: strongest        # strongest | last | dual (RS-16 DIFOP byte 300)
    lidar_ip: 192.168.1.200
    host_ip: 192.168.1.102
    msop_port: 6699               # source port equals destination port (rig.md)
    difop_port: 7788
    range_min_m: 0.4
    range_max_m: 150.0
    scan_cut_azimuth_deg: 0.0     # where rotations are cut into scans
    # Used only when no DIFOP has arrived yet (drivers warn); per-unit values come from DIFOP.
    nominal_vertical_angles_deg: [-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1]
    T_base_lidar:
      xyz: [0.05, 0.0, 0.35]
      rpy_deg: [0.0, 0.0, 0.0]
  - id: lidar_t
    model: RS-16
    rpm: 600
    return_mode: strongest
    lidar_ip: 192.168.1.201
    host_ip: 192.168.1.102
    msop_port: 6700
    difop_port: 7789
    range_min_m: 0.4
    range_max_m: 150.0
    scan_cut_azimuth_deg: 0.0
    nominal_vertical_angles_deg: [-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1]
    T_base_lidar:
      xyz: [0.12, 0.0, 0.20]
      rpy_deg: [0.0, 25.0, 0.0]    # scan plane tilted 25 deg, x axis turned down toward -z

imu:
  id: imu
  model: MTi-3
  device: /dev/armap-imu          # udev name of the UART
  baud: 115200                    # 8N1, no flow control
  output_rate_hz: 100
  # SetOutputConfiguration entries (data id and rate): rig.md "IMU behaviour".
  outputs:
    - {name: PacketCounter, data_id: 0x1020, rate_hz: 65535}
    - {name: SampleTimeFine, data_id: 0x1060, rate_hz: 65535}
    - {name: Quaternion, data_id: 0x2010, rate_hz: 100}
    - {name: Acceleration, data_id: 0x4020, rate_hz: 100}
    - {name: RateOfTurn, data_id: 0x8020, rate_hz: 100}
    - {name: StatusWord, data_id: 0xE020, rate_hz: 65535}
  sync:
    function: send_latest         # SetSyncSettings function 8 (the only one an MTi-3 offers on In1)
    line: in1                     # SYNC_IN pin, driven by the time server's 100 Hz pulse
    polarity: rising
    delay_us: 0
  sample_time_fine_hz: 10000      # SampleTimeFine ticks of the IMU's own clock
  T_base_imu:
    xyz: [0.0, 0.0, 0.0]
    rpy_deg: [0.0, 0.0, 0.0]

camera:
  id: cam360
  usb_vendor_id: 0x2e1a           # looked up in the camera's USB descriptor at install time
  usb_product_id: 0x0002
  v4l2_device: /dev/video0
  capture_timeout_ms: 3000
  backend: v4l2                   # v4l2 | directory (then `directory: PATH` holding camera/<id>/lens<k>.jpg)
  lenses:
    - id: cam0
      width: 2304
      height: 3840
      model: kannala_brandt       # OpenCV fisheye (equidistant) model
      intrinsics: {fx: 930.0, fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}
      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, -90.0]}
    - id: cam1
      width: 2304
      height: 3840
      model: kannala_brandt
      intrinsics: {fx: 930.0, fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}
      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 0.0]}
    - id: cam2
      width: 2304
      height: 3840
      model: kannala_brandt
      intrinsics: {fx: 930.0, fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}
      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 90.0]}
    - id: cam3
      width: 2304
      height: 3840
      model: kannala_brandt
      intrinsics: {fx: 930.0, fy: 930.0, cx: 1152.0, cy: 1920.0, k1: 0.02, k2: -0.01, k3: 0.003, k4: -0.0005}
      T_base_cam: {xyz: [0.0, 0.0, 0.55], rpy_deg: [-90.0, 0.0, 180.0]}

time_server:
  can_interface: can0
  bitrate: 500000
  ids:                            # classic CAN 2.0A, 11-bit (rig.md "Time server on CAN")
    pps: 0x080
    imu_pulse: 0x081
    cam_fired: 0x082
    status: 0x083
    cam_trigger: 0x090
  imu_pulse_hz: 100
  cam_fire_timeout_ms: 50         # the board fires within 5 ms; allow bus latency on top
  transport: socketcan            # socketcan | unix (UNIX datagrams of struct can_frame: replay, desks)
  unix_address: "@armap-can"      # transport: unix only; '@' = Linux abstract socket name
  unix_peer_address: "@armap-timeserver"

daemon:
  bundle_root: /srv/scans         # one capture bundle per session below this folder
  udp_receive_buffer_bytes: 8388608
  dds_domain_id: 0
  status_rate_hz: 5
  watchdog_period_ms: 2500
  # dds_interface: lo             # pin DDS to one interface (a desk); unset: Cyclone picks
  # dds_security: /etc/armap/dds/daemon  # DDS Security on: the daemon's folder of scripts/dds-security/make-certs.sh
  lock_memory: true               # mlockall: no page fault on the receive path
  fsync_period_ms: 1000           # at most this much of the recording is lost to a power cut
  min_free_disk_mb: 2048          # the bundle is closed cleanly below this
  recorder_backlog_s: 10          # seconds of every stream the recorder's rings hold
  threads:                        # rt_priority 1..99 = SCHED_FIFO, 0 = SCHED_OTHER; cpus [] = any
    lidar_receive: {rt_priority: 60, cpus: []}
    can: {rt_priority: 58, cpus: []}
    imu: {rt_priority: 55, cpus: []}
    camera: {rt_priority: 0, cpus: []}
    pipeline: {rt_priority: 0, cpus: []}
    recorder: {rt_priority: 0, cpus: []}
    dds: {rt_priority: 0, cpus: []}
