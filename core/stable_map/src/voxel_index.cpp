#include "armap/stable_map/voxel_index.hpp"

namespace armap::stable_map {

std::size_t VoxelIndex::mix(VoxelKey key) {
  // splitmix64's finaliser: neighbouring cells land far apart.
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ULL;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebULL;
  key ^= key >> 31;
  return static_cast<std::size_t>(key);
}

std::uint32_t VoxelIndex::find(VoxelKey key) const {
  if (slots_.empty()) return kNoIndex;
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = mix(key) & mask;; i = (i + 1) & mask) {
    const Slot& s = slots_[i];
    if (s.index == kNoIndex) return kNoIndex;
    if (s.key == key) return s.index;
  }
}

void VoxelIndex::insert(VoxelKey key, std::uint32_t index) {
  if (2 * (size_ + 1) > slots_.size()) grow();
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = mix(key) & mask;
  while (slots_[i].index != kNoIndex) i = (i + 1) & mask;
  slots_[i] = {key, index};
  ++size_;
}

void VoxelIndex::grow() {
  std::vector<Slot> old;
  old.swap(slots_);
  slots_.assign(old.empty() ? 1024 : 2 * old.size(), Slot{0, kNoIndex});
  const std::size_t mask = slots_.size() - 1;
  for (const Slot& s : old) {
    if (s.index == kNoIndex) continue;
    std::size_t i = mix(s.key) & mask;
    while (slots_[i].index != kNoIndex) i = (i + 1) & mask;
    slots_[i] = s;
  }
}

}  // namespace armap::stable_map
