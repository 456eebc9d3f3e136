// Loop candidates verified while the odometry still runs: each submap, as soon as the submap
// thread closes it, is handed here; a thread of its own prepares it for GICP and verifies every
// candidate it is the newer submap of (submap::loop_candidates_of). The pairs and their verdicts
// depend on the two submaps only, so the results are those of verifying find_loop_candidates'
// pairs after the walk, in the same order; the odometry thread keeps one core and this thread
// shares the other with the submap thread, which leaves it idle most of the time.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <optional>
#include <thread>
#include <vector>

#include "armap/gicp/prepared_cloud.hpp"
#include "armap/loop/verifier.hpp"
#include "armap/submap/loop_candidates.hpp"
#include "armap/submap/submap.hpp"
#include "sweep_queue.hpp"

namespace armap::tools {

class IncrementalLoops {
 public:
  IncrementalLoops(const loop::VerifierParams& verifier, const gicp::PreprocessParams& preprocess);
  ~IncrementalLoops();  // stops and joins the thread if finish() was not called
  IncrementalLoops(const IncrementalLoops&) = delete;
  IncrementalLoops& operator=(const IncrementalLoops&) = delete;

  // A closed submap (copied: what the candidates and GICP need). False once the thread failed.
  bool push(const submap::Submap& s);
  // No more submaps: the thread stops after the candidate it is verifying (what is still queued
  // is left for the caller to verify on every core: the walk's end is a revisit of its start, so
  // its last submaps bring many candidates at once), and the thread's error is rethrown, if any.
  void finish();

  // After finish(): the candidates verified, a prefix of find_loop_candidates' pairs in its order,
  // and their results.
  const std::vector<submap::LoopCandidate>& candidates() const { return candidates_; }
  std::vector<loop::LoopResult>& results() { return results_; }

 private:
  void run();

  loop::LoopVerifier verifier_;
  gicp::PreprocessParams preprocess_;
  SweepQueue<submap::Submap> queue_;
  std::vector<submap::Submap> heads_;  // every submap without its sweeps' data: poses, stamps, path
  std::vector<std::optional<gicp::PreparedCloud>> prepared_;
  std::vector<submap::LoopCandidate> candidates_;
  std::vector<loop::LoopResult> results_;
  std::exception_ptr error_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  bool finished_ = false;
};

}  // namespace armap::tools
