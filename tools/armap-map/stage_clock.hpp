// Wall and CPU time of each stage of a run and the process's memory peak after it: what
// summary.json reports per stage (a 3-minute walk must map in under a minute on two cores, and
// which stage spends it is the first question when it does not).
#pragma once

#include <string>
#include <vector>

namespace armap::tools {

struct StageTime {
  std::string name;
  double wall_s = 0, cpu_s = 0;  // cpu: all threads of the process
  double peak_rss_mb = 0;        // the process's peak resident memory when the stage ended
};

class StageClock {
 public:
  void start(std::string name);  // ends the running stage, if any
  void stop();
  const std::vector<StageTime>& stages() const { return stages_; }
  double total_wall_s() const;

  static double process_cpu_s();
  static double peak_rss_mb();

 private:
  bool running_ = false;
  double wall0_ = 0, cpu0_ = 0;
  std::vector<StageTime> stages_;
};

}  // namespace armap::tools
