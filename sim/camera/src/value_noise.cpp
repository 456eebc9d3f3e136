#include "armap/sim/camera/value_noise.hpp"

#include <cmath>

#include "armap/sim/common/random.hpp"

namespace armap::sim {

float cell_random(std::int64_t i, std::int64_t j, std::uint32_t salt) {
  // A 64-bit mix (splitmix64's finaliser) of the cell and the salt.
  std::uint64_t z = static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL ^
                    static_cast<std::uint64_t>(j) * 0xc2b2ae3d27d4eb4fULL ^ (std::uint64_t{salt} << 32);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<float>(z >> 40) * 0x1.0p-24f;
}

ValueNoise::ValueNoise(std::uint64_t seed) : table_(static_cast<std::size_t>(kSize) * kSize) {
  Random rng(seed, "camera-value-noise");
  for (float& v : table_) v = static_cast<float>(rng.uniform(-1.0, 1.0));
  // The noise's distribution, from 128 x 128 samples between the lattice points: for each
  // threshold, the share above it and the mean of a fleck's profile (speckle() without edges).
  constexpr int kSamples = 128;
  std::vector<float> values;
  values.reserve(kSamples * kSamples);
  for (int j = 0; j < kSamples; ++j) {
    for (int i = 0; i < kSamples; ++i) values.push_back(at((i + 0.37) * 1.731, (j + 0.61) * 1.677));
  }
  coverage_.assign(kCoverageSteps + 1, 0.0f);
  speckle_mean_.assign(kCoverageSteps + 1, 0.0f);
  for (int k = 0; k <= kCoverageSteps; ++k) {
    const float threshold = -1.0f + 2.0f * static_cast<float>(k) / kCoverageSteps;
    double above = 0.0, profile = 0.0;
    for (float v : values) {
      if (v <= threshold) continue;
      above += 1.0;
      profile += 0.55 + 0.45 * std::min(1.0, static_cast<double>(v - threshold) / 0.35);
    }
    coverage_[static_cast<std::size_t>(k)] = static_cast<float>(above / static_cast<double>(values.size()));
    speckle_mean_[static_cast<std::size_t>(k)] = static_cast<float>(profile / static_cast<double>(values.size()));
  }
}

}  // namespace armap::sim
