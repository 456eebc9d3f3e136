# tests for sim/camera: the lens renderer against hand-worked cases, the textures, and OpenCV's
# feature matching on the simulator's images (the issue's feature test).
armap_test(sim_camera_lens_renderer_test SOURCES lens_renderer_test.cpp DEPS armap_sim_camera)
armap_test(sim_camera_surface_texture_test SOURCES surface_texture_test.cpp DEPS armap_sim_camera)
# OpenCV only here (Debian's split packages, scripts/install-deps.sh): nothing else links it.
find_package(OpenCVSplit)
if(OpenCVSplit_FOUND)
  armap_test(sim_camera_feature_match_test SOURCES feature_match_test.cpp
             DEPS armap_sim_camera armap_sim_scan armap_test_support nlohmann_json::nlohmann_json OpenCVSplit::OpenCVSplit
             TIMEOUT 600)
else()
  message(WARNING "OpenCV's split packages (libopencv-features2d-dev, -imgcodecs-dev, -imgproc-dev, -calib3d-dev) "
                  "not found: sim_camera_feature_match_test is not built (scripts/install-deps.sh installs them)")
endif()
