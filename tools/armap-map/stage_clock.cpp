#include "stage_clock.hpp"

#include <sys/resource.h>

#include <chrono>
#include <ctime>

namespace armap::tools {

namespace {
double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

double StageClock::process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double StageClock::peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

void StageClock::start(std::string name) {
  stop();
  stages_.push_back({std::move(name), 0, 0, 0});
  wall0_ = wall_now();
  cpu0_ = process_cpu_s();
  running_ = true;
}

void StageClock::stop() {
  if (!running_) return;
  StageTime& s = stages_.back();
  s.wall_s = wall_now() - wall0_;
  s.cpu_s = process_cpu_s() - cpu0_;
  s.peak_rss_mb = peak_rss_mb();
  running_ = false;
}

double StageClock::total_wall_s() const {
  double t = 0;
  for (const StageTime& s : stages_) t += s.wall_s;
  return t;
}

}  // namespace armap::tools
