#include "incremental_loops.hpp"

#include <utility>

#include "armap/loop/candidate.hpp"

namespace armap::tools {
namespace {

// Submaps are a few a minute; the queue only has to keep the submap thread from ever waiting.
constexpr std::size_t kQueuedSubmaps = 4096;

}  // namespace

IncrementalLoops::IncrementalLoops(const loop::VerifierParams& verifier, const gicp::PreprocessParams& preprocess)
    : verifier_(verifier), preprocess_(preprocess), queue_(kQueuedSubmaps), thread_([this] { run(); }) {}

IncrementalLoops::~IncrementalLoops() {
  if (thread_.joinable()) {
    queue_.stop();
    thread_.join();
  }
}

bool IncrementalLoops::push(const submap::Submap& s) {
  submap::Submap copy;
  copy.index = s.index;
  copy.stamp_tst_us = s.stamp_tst_us;
  copy.T_map_submap = s.T_map_submap;
  copy.path_m = s.path_m;
  copy.points = s.points;
  return queue_.push(std::move(copy));
}

void IncrementalLoops::finish() {
  if (finished_) return;
  finished_ = true;
  stopping_ = true;
  queue_.stop();
  thread_.join();
  if (error_) std::rethrow_exception(error_);
}

void IncrementalLoops::run() {
  try {
    while (std::optional<submap::Submap> s = queue_.pop()) {
      const std::size_t newer = heads_.size();
      if (s->index != newer) throw std::logic_error("IncrementalLoops: submaps out of order");
      prepared_.emplace_back();
      std::vector<Eigen::Vector3f> points = std::move(s->points);
      heads_.push_back(std::move(*s));
      for (const submap::LoopCandidate& c : submap::loop_candidates_of(heads_, newer)) {
        if (stopping_) return;  // the rest of this submap's candidates are the caller's
        for (const std::size_t k : {c.older, c.newer}) {
          if (!prepared_[k]) {
            // Only a submap in a candidate is prepared; its points are kept until then.
            prepared_[k] = gicp::preprocess(k == newer ? points : heads_[k].points, preprocess_);
            if (k != newer) heads_[k].points = {};
          }
        }
        candidates_.push_back(c);
        results_.push_back(verifier_.verify(*prepared_[c.older], *prepared_[c.newer],
                                            loop::odometry_candidate(heads_[c.older], heads_[c.newer])));
      }
      if (!prepared_[newer]) heads_[newer].points = std::move(points);  // may be an older one later
    }
  } catch (...) {
    error_ = std::current_exception();
    queue_.stop();
  }
}

}  // namespace armap::tools
