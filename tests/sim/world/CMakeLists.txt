# tests for sim/world
armap_test(sim_world_scene_loader_test SOURCES scene_loader_test.cpp DEPS armap_sim_world)
