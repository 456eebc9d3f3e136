# armap_clock: the TST timeline of the IMU's samples (SendLatest answers to the time server's pulses).
armap_library(armap_clock
  SOURCES src/line_band_bounds.cpp src/imu_sample_clock.cpp src/live_pulse_pairing.cpp src/host_tst_model.cpp
  DEPS armap_core)
