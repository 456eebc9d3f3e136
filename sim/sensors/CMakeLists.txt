# armap_sim_sensors: what each simulated device puts on its wire (RS-16 MSOP/DIFOP, MTi-3 Xbus,
# the time server's CAN frames) and the host clock that stamps it.
set(_sensors_wire_sources
  src/rs16_time_temperature.cpp
  src/rs16_msop_encoder.cpp
  src/rs16_difop_encoder.cpp
  src/gprmc.cpp
  src/mtdata2_encoder.cpp
  src/can_bit_timing.cpp
  src/time_server_simulator.cpp
  src/host_clock_model.cpp)
set(_sensors_world_sources
  src/rs16_simulator.cpp
  src/mti3_clock.cpp
  src/mti3_simulator.cpp)
if(TARGET armap_sim_world)
  armap_library(armap_sim_sensors
    SOURCES ${_sensors_wire_sources} ${_sensors_world_sources}
    DEPS armap_core armap_sim_common armap_sim_world)
else()
  # sim/world not built yet: only the parts that need no scene.
  armap_library(armap_sim_sensors
    SOURCES ${_sensors_wire_sources}
    DEPS armap_core armap_sim_common)
  target_include_directories(armap_sim_sensors PUBLIC ${PROJECT_SOURCE_DIR}/sim/world/include)
endif()
