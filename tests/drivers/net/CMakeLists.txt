# tests of drivers/net: real UDP sockets on 127.0.0.1, real pcap files.
armap_test(net_udp_source_test SOURCES udp_source_test.cpp DEPS armap_drivers_net LABELS drivers net)
armap_test(net_pcap_source_test SOURCES pcap_source_test.cpp DEPS armap_test_support armap_drivers_net nlohmann_json::nlohmann_json
           LABELS drivers net)
armap_test(net_udp_binding_test SOURCES udp_binding_test.cpp DEPS armap_drivers_net LABELS drivers net)
armap_test(net_allocation_test SOURCES allocation_test.cpp DEPS armap_drivers_net armap_test_counting_allocator
           LABELS drivers net)
# The bundle test runs the simulator: build it with the test so the test does not skip.
if(TARGET armap-sim)
  add_dependencies(net_pcap_source_test armap-sim)
endif()
