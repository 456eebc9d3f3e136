# tests of drivers/camera
armap_test(test_camera_capture_sequence SOURCES capture_sequence_test.cpp DEPS armap_drivers_camera)
