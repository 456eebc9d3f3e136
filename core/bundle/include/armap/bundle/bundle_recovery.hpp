// Closes a bundle whose recording was cut off (power loss, crash): its manifest still says
// "recording". The streams are read to their last complete records and the manifest is rewritten
// (atomically) with what is really there and closing_state "recovered". The stream files
// themselves are never touched (the writers are append-only): readers drop the tails again (a cut
// record, a power loss's zero fill, garbage) and say what they dropped; RecoveryResult::tails
// describe them for the tool.
#pragma once

#include <string>
#include <vector>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/bundle/manifest.hpp"

namespace armap::bundle {

struct RecoveryResult {
  Manifest manifest;              // as written
  std::vector<StreamTail> tails;  // per stream: complete records and dropped tail bytes
};

// Throws std::runtime_error if the bundle has no manifest or was closed cleanly.
RecoveryResult recover_bundle(const std::string& dir, const BundleOpenOptions& options = {});

}  // namespace armap::bundle
