# tests of drivers/robosense (and of tools/armap-decode, which is a thin front end over it)
armap_test(robosense_msop_packet_test SOURCES msop_packet_test.cpp DEPS armap_drivers_robosense)
armap_test(robosense_difop_packet_test SOURCES difop_packet_test.cpp DEPS armap_drivers_robosense)
armap_test(robosense_msop_decoder_test SOURCES msop_decoder_test.cpp DEPS armap_drivers_robosense)
