# Synthetic clouds built in the tests (the room of tests/core/registration, a corridor, a hall with
# pillars at a fixed pitch), so every pose is known exactly and no bundle is needed.
armap_test(test_loop_verifier SOURCES verifier_test.cpp DEPS armap_loop armap_registration_test_scenes)
armap_test(test_loop_pairwise SOURCES pairwise_consistency_test.cpp DEPS armap_loop)
armap_test(test_loop_json SOURCES loops_json_test.cpp DEPS armap_loop armap_registration_test_scenes)
