# Tests on the real captures of ARMAP_SHARED_DATA (../shared/data/real), read in place, never copied
# (licences: each folder's SOURCE.md); every test skips when its data is absent. Label `real`.
armap_test(test_real_kitti_pair SOURCES kitti_pair_test.cpp
  DEPS armap_io armap_features armap_registration LABELS real)
