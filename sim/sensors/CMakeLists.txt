# armap_sim_sensors: what each simulated device puts on its wire (RS-16 MSOP/DIFOP, MTi-3 Xbus,
# the time server's CAN frames) and the host clock that stamps it.
armap_library(armap_sim_sensors
  SOURCES
    src/rs16_time_temperature.cpp
    src/rs16_msop_encoder.cpp
    src/rs16_difop_encoder.cpp
    src/gprmc.cpp
    src/rs16_simulator.cpp
    src/mtdata2_encoder.cpp
    src/mti3_clock.cpp
    src/mti3_simulator.cpp
    src/can_bit_timing.cpp
    src/time_server_simulator.cpp
    src/host_clock_model.cpp
  DEPS armap_core armap_io armap_sim_common armap_sim_world armap_drivers_robosense)
