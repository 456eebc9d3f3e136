# Tests for core/eval and the armap-eval tool run as a user would run it.
armap_test(test_eval_umeyama SOURCES umeyama_test.cpp DEPS armap_eval)
armap_test(test_eval_association SOURCES association_test.cpp DEPS armap_eval)
armap_test(test_eval_umeyama_numpy SOURCES umeyama_numpy_test.cpp DEPS armap_eval armap_test_support)
armap_test(test_eval_ate SOURCES ate_test.cpp DEPS armap_eval)
armap_test(test_eval_rpe SOURCES rpe_test.cpp DEPS armap_eval)
armap_test(test_eval_trajectory_file SOURCES trajectory_file_test.cpp DEPS armap_eval armap_io armap_test_support)
armap_test(test_eval_map_sharpness SOURCES map_sharpness_test.cpp DEPS armap_eval)
armap_test(test_eval_map_accuracy SOURCES map_accuracy_test.cpp DEPS armap_eval)
