# Tests for core/io: one GTest binary per file.
armap_test(test_io_byte_order SOURCES byte_order_test.cpp DEPS armap_io)
armap_test(test_io_pcap SOURCES pcap_test.cpp DEPS armap_test_support armap_io PkgConfig::PCAP)
armap_test(test_io_udp_frame SOURCES udp_frame_test.cpp DEPS armap_test_support armap_io)
armap_test(test_io_candump SOURCES candump_test.cpp DEPS armap_test_support armap_io)
armap_test(test_io_xbus SOURCES xbus_test.cpp DEPS armap_test_support armap_io)
armap_test(test_io_tum SOURCES tum_test.cpp DEPS armap_test_support armap_io)
armap_test(test_io_ply SOURCES ply_test.cpp DEPS armap_test_support armap_io)
armap_test(test_io_pcd SOURCES pcd_test.cpp DEPS armap_test_support armap_io)
