# tests of drivers/timeserver
armap_test(test_timeserver_codec SOURCES ts_codec_test.cpp DEPS armap_drivers_timeserver armap_sim_sensors)
