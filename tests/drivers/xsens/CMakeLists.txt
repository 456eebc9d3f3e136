# tests of drivers/xsens
armap_test(test_xsens_mtdata2_golden SOURCES mtdata2_golden_test.cpp DEPS armap_drivers_xsens)
armap_test(test_xsens_mtdata2_hostile SOURCES mtdata2_hostile_test.cpp DEPS armap_drivers_xsens)
armap_test(test_xsens_mtdata2_allocation SOURCES mtdata2_allocation_test.cpp DEPS armap_drivers_xsens armap_test_counting_allocator)
armap_test(test_xsens_serial_port SOURCES serial_port_test.cpp DEPS armap_test_support armap_xsens_emulator)
armap_test(test_xsens_session SOURCES mti3_session_test.cpp DEPS armap_test_support armap_xsens_emulator TIMEOUT 120)
armap_test(test_xsens_pseudo_terminal_link SOURCES pseudo_terminal_link_test.cpp DEPS armap_test_support armap_xsens_emulator)
armap_test(test_xsens_session_machine SOURCES mti3_session_machine_test.cpp DEPS armap_test_support armap_xsens_emulator)
# The committed excerpt of the einride captures is what it says it is (data/einride/SOURCE.md).
add_test(NAME xsens_einride_excerpt_digest COMMAND sha256sum --check --strict SHA256SUMS
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/data/einride)
