# tests for core/clock (label `clock`): the IMU sample clock against the simulator's MTi-3 truth.
armap_test(core_clock_imu_sample_clock_test SOURCES imu_sample_clock_test.cpp DEPS armap_clock armap_sim_sensors LABELS clock TIMEOUT 300)
armap_test(core_clock_line_band_bounds_test SOURCES line_band_bounds_test.cpp DEPS armap_clock LABELS clock)
armap_test(core_clock_live_pulse_pairing_test SOURCES live_pulse_pairing_test.cpp DEPS armap_clock LABELS clock)
armap_test(core_clock_host_tst_model_test SOURCES host_tst_model_test.cpp DEPS armap_clock LABELS clock)
