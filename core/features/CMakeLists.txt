# armap_features: improved LOAM edge/planar features (paper IV-B, eq. 1-4).
armap_library(armap_features SOURCES src/feature_extractor.cpp src/feature_ablation.cpp DEPS armap_core)
# armap_features_eval: scores features against simulator ground truth (no drivers, no file I/O).
armap_library(armap_features_eval SOURCES src/surface_truth.cpp src/feature_scoring.cpp
              DEPS armap_features armap_io)
