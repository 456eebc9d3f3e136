// The two kinds of LOAM feature (paper IV-B): points on sharp edges, matched to lines, and points on
// smooth surfaces, matched to planes. Code that treats both alike keeps them in a PerFeatureKind.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace armap {

enum class FeatureKind : std::uint8_t { kEdge = 0, kPlanar = 1 };

inline constexpr std::array<FeatureKind, 2> kFeatureKinds = {FeatureKind::kEdge, FeatureKind::kPlanar};

template <class T>
struct PerFeatureKind {
  std::array<T, 2> of_kind{};
  T& operator[](FeatureKind k) { return of_kind[static_cast<std::size_t>(k)]; }
  const T& operator[](FeatureKind k) const { return of_kind[static_cast<std::size_t>(k)]; }
};

constexpr const char* to_string(FeatureKind kind) { return kind == FeatureKind::kEdge ? "edge" : "planar"; }

}  // namespace armap
