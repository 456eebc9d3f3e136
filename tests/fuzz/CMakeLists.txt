# libFuzzer targets and their corpora (see tests/fuzz/README.md). Every target also builds a
# corpus regression runner, registered with ctest under the label fuzz-regression, in any build.
option(ARMAP_FUZZ "Build the libFuzzer binaries (clang, with -DARMAP_SANITIZER=address,undefined)" OFF)
include(ArmapFuzz)

set(_fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

armap_fuzz_target(fuzz_pcap_reader SOURCES pcap_reader_fuzz.cpp DEPS armap_io CORPUS ${_fuzz_corpus}/pcap_reader)
armap_fuzz_target(fuzz_candump SOURCES candump_fuzz.cpp DEPS armap_io CORPUS ${_fuzz_corpus}/candump)
armap_fuzz_target(fuzz_xbus_framer SOURCES xbus_framer_fuzz.cpp DEPS armap_io CORPUS ${_fuzz_corpus}/xbus_framer)
armap_fuzz_target(fuzz_cloud_reader SOURCES cloud_reader_fuzz.cpp DEPS armap_io CORPUS ${_fuzz_corpus}/cloud_reader)
armap_fuzz_target(fuzz_image_reader SOURCES image_reader_fuzz.cpp DEPS armap_io CORPUS ${_fuzz_corpus}/image_reader)

# Decoders of the drivers layer.
armap_fuzz_target(fuzz_mtdata2 SOURCES mtdata2_fuzz.cpp DEPS armap_drivers_xsens armap_io
                  CORPUS ${_fuzz_corpus}/mtdata2)
armap_fuzz_target(fuzz_rs16 SOURCES rs16_fuzz.cpp DEPS armap_drivers_robosense armap_config armap_io
                  CORPUS ${_fuzz_corpus}/rs16)
armap_fuzz_target(fuzz_ts_codec SOURCES ts_codec_fuzz.cpp DEPS armap_drivers_timeserver armap_io
                  CORPUS ${_fuzz_corpus}/ts_codec)
