# tests for core/config: one binary per file (armap_test). They read the repo's
# firmware_config/rig.yaml through ARMAP_SOURCE_DIR, which armap_test puts in the environment.
armap_test(test_core_config_rig_load SOURCES rig_config_load_test.cpp DEPS armap_config)
armap_test(test_core_config_rig_errors SOURCES rig_config_errors_test.cpp DEPS armap_config)
armap_test(test_core_config_rig_roundtrip SOURCES rig_config_roundtrip_test.cpp DEPS armap_config)
# The strict scalar syntax is internal to armap_config, so this test sees its private headers.
armap_test(test_core_config_scalar_text SOURCES scalar_text_test.cpp DEPS armap_config)
target_include_directories(test_core_config_scalar_text PRIVATE ${PROJECT_SOURCE_DIR}/core/config/src)
armap_test(test_core_config_mounts_file SOURCES mounts_file_test.cpp DEPS armap_config)
