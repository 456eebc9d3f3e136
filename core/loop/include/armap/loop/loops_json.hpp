// loops.json: every candidate with its pair, initial pose, registered pose, every signal, the
// verdict and, for accepted loops, the relative pose and its 6x6 information. Poses are
// {"t": [x, y, z] (m), "q": [x, y, z, w]} (Hamilton, Eigen's order); the information is 36 numbers,
// row-major, order (w_xyz, v_xyz) (verifier.hpp). core/ does no file I/O: the caller writes the text
// (io::write_file_durably).
#pragma once

#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/loop/pairwise_consistency.hpp"
#include "armap/loop/verifier.hpp"

namespace armap::loop {

nlohmann::json to_json(const LoopResult& result);
// The inverse of to_json; std::invalid_argument naming the first missing or malformed field.
LoopResult loop_result_from_json(const nlohmann::json& j);

// {"format": "armap-loops", "version": 1, "params": {...}, "counts": {candidates, accepted, and
// one per verdict}, "candidates": [to_json ...]}.
nlohmann::json loops_document(std::span<const LoopResult> results, const VerifierParams& params);
std::string loops_json_text(std::span<const LoopResult> results, const VerifierParams& params);

}  // namespace armap::loop
