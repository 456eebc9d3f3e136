#include "armap/sim/surface_sampler.hpp"

namespace armap::sim {

SurfaceSamples sample_surfaces(const Scene&, double) { return {}; }

}  // namespace armap::sim
