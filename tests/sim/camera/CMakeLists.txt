# tests for sim/camera: the lens renderer against hand-worked cases, the textures.
armap_test(sim_camera_lens_renderer_test SOURCES lens_renderer_test.cpp DEPS armap_sim_camera)
armap_test(sim_camera_surface_texture_test SOURCES surface_texture_test.cpp DEPS armap_sim_camera)
