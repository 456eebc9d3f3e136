#include "daemon.hpp"

#include <sys/resource.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "armap/daemon/host_clock.hpp"
#include "armap/daemon/thread_setup.hpp"

namespace armap::daemon {

Daemon::Daemon(const config::RigConfig& rig, DaemonOptions options)
    : rig_(rig), options_(std::move(options)), rings_(std::make_unique<DaemonRings>(ring_sizes_for(rig))) {
  // Every link is opened here, before any thread runs, so a broken one stops the start with its
  // name and READY is only sent for a daemon whose sensors are all configured.
  refuse_if_lidar_ports_taken(rig_);
  receive_ = std::make_unique<LidarReceiveStage>(rig_, *rings_, health_, recording_);
  time_server_ = std::make_unique<TimeServerStage>(rig_, *rings_, health_, recording_);
  imu_ = std::make_unique<ImuStage>(rig_, *rings_, health_, recording_);
  PipelineOptions pipeline;
  pipeline.on_pose = [this] { dds_->wake(); };
  pipeline_ = std::make_unique<PipelineStage>(rig_, receive_->bindings(), *rings_, health_, pipeline);
  RecorderOptions recorder;
  recorder.software_version = options_.software_version;
  recorder.rig_yaml = options_.rig_text;
  recorder.rig_source = options_.rig_path;
  recorder_ = std::make_unique<RecorderStage>(rig_, recorder, *rings_, health_, session_, recording_);
  DdsStageOptions dds;
  dds.enabled = options_.dds;
  dds.pose_log = options_.pose_log;
  dds_ = std::make_unique<DdsStage>(rig_, dds, *rings_, health_, session_);

  watchdog_.watch("lidar receive", health_.receive.heartbeat);
  watchdog_.watch("imu", health_.imu.heartbeat);
  watchdog_.watch("time server", health_.time_server.heartbeat);
  watchdog_.watch("pipeline", health_.pipeline.heartbeat);
  watchdog_.watch("recorder", health_.recorder.heartbeat);
  watchdog_.watch("dds", dds_->heartbeat_counter());
}

Daemon::~Daemon() { stop(); }

namespace {

ThreadSettings thread_settings(const config::ThreadConfig& c) {
  ThreadSettings s;
  s.rt_priority = c.rt_priority;
  s.cpus = c.cpus;
  return s;
}

// The thread's name, priority and CPUs as the rig file says, one log line if refused.
template <class Body>
std::thread start_thread(const std::string& name, const config::ThreadConfig& c, Body body,
                         const std::function<void(NoticeLevel, const std::string&)>& log) {
  return std::thread([name, c, body = std::move(body), log]() mutable {
    const ThreadSetupReport report = apply_thread_settings(name, thread_settings(c));
    if (!report.ok()) log(NoticeLevel::kWarning, report.describe());
    body();
  });
}

}  // namespace

void Daemon::start(const std::function<void(NoticeLevel, const std::string&)>& log) {
  started_mono_ns_ = monotonic_ns();
  const config::DaemonThreads& t = rig_.daemon.threads;
  if (!options_.record_dir.empty()) {
    if (!options_.pose_log.empty()) recorder_->register_extra_file("online_trajectory.tum");
    // Open before any thread runs: whatever arrives once the inputs start is recorded (a request
    // taken by the recorder thread later lost the first datagrams to a fast sender), and a
    // folder that cannot be a bundle stops the daemon here, by name, instead of a quiet idle.
    const SessionAnswer a = recorder_->start_before_run(options_.record_dir);
    if (!a.ok) throw std::runtime_error("--record " + options_.record_dir + ": " + a.reason);
  }
  // Consumers first, so nothing waits in a ring for a thread not yet started.
  recorder_thread_ = start_thread("recorder", t.recorder, [this] { recorder_->run(stop_recorder_); }, log);
  pipeline_thread_ = start_thread("pipeline", t.pipeline, [this] { pipeline_->run(stop_pipeline_); }, log);
  dds_thread_ = start_thread("dds", t.dds, [this] { dds_->run(stop_dds_); }, log);
  input_threads_.push_back(start_thread("lidar_rx", t.lidar_receive, [this] { receive_->run(stop_inputs_); }, log));
  input_threads_.push_back(start_thread("can", t.can, [this] { time_server_->run(stop_inputs_); }, log));
  input_threads_.push_back(start_thread("imu", t.imu, [this] { imu_->run(stop_inputs_); }, log));
}

void Daemon::stop() {
  // Inputs first, then each consumer once what it consumes has stopped: nothing received is left
  // in a ring when the recorder closes the bundle.
  stop_inputs_.store(true);
  for (std::thread& th : input_threads_) {
    if (th.joinable()) th.join();
  }
  input_threads_.clear();
  stop_pipeline_.store(true);
  if (pipeline_thread_.joinable()) pipeline_thread_.join();
  // The DDS thread writes the pose log (online_trajectory.tum, a file of the bundle): let it take
  // the last poses before the recorder closes the bundle and lists the file's size. It takes them
  // within its 10 ms turn; 2 s bounds the wait should it be stuck.
  if (dds_thread_.joinable()) {
    const HostNs give_up = monotonic_ns() + 2'000'000'000;
    while (rings_->poses.size_approx() > 0 && monotonic_ns() < give_up) {
      dds_->wake();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  stop_recorder_.store(true);
  if (recorder_thread_.joinable()) recorder_thread_.join();
  stop_dds_.store(true);
  if (dds_thread_.joinable()) dds_thread_.join();
}

std::vector<std::string> Daemon::run_summary() const {
  std::vector<std::string> lines;
  const ReceiveHealth& r = health_.receive;
  std::string drops = "drops:";
  for (std::size_t i = 0; i < rig_.lidars.size(); ++i) {
    const LidarReceiveHealth& l = r.lidars[i];
    drops += " " + rig_.lidars[i].id + " " + std::to_string(read(l.datagrams)) + " datagrams (kernel " +
             std::to_string(read(l.kernel_drops)) + ", pipeline " + std::to_string(read(l.pipeline_drops)) +
             ", recorder " + std::to_string(read(l.recorder_drops)) + ");";
  }
  drops += " imu pipeline " + std::to_string(read(health_.imu.pipeline_drops)) + ", recorder " +
           std::to_string(read(health_.imu.recorder_drops)) + "; can pipeline " +
           std::to_string(read(health_.time_server.pipeline_drops)) + ", recorder " +
           std::to_string(read(health_.time_server.recorder_drops)) + "; poses " +
           std::to_string(read(health_.pipeline.pose_drops)) + "; foreign senders " +
           std::to_string(read(r.unknown_sender));
  lines.push_back(drops);
  lines.push_back(dds_->latency_summary() + "; " + std::to_string(read(health_.pipeline.sweeps)) + " sweeps, " +
                  std::to_string(read(health_.pipeline.lost)) + " lost");
  const PipelineHealth& p = health_.pipeline;
  char clock_text[200];
  std::snprintf(clock_text, sizeof clock_text,
                "host clock vs TST: drift %.2f ppm, lower-envelope residual %.1f us rms, %llu outlier seconds, "
                "%llu steps",
                static_cast<double>(p.host_tst_drift_ppb.load()) * 1e-3,
                static_cast<double>(read(p.host_tst_residual_ns)) * 1e-3,
                static_cast<unsigned long long>(read(p.host_tst_outliers)),
                static_cast<unsigned long long>(read(p.host_tst_resets)));
  lines.push_back(clock_text);
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const double cpu_s = static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
                       static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
  const double wall_s = static_cast<double>(monotonic_ns() - started_mono_ns_) * 1e-9;
  char text[200];
  std::snprintf(text, sizeof text, "cpu %.1f s over %.1f s (%.2f cores), max resident %.0f MB", cpu_s, wall_s,
                wall_s > 0 ? cpu_s / wall_s : 0.0, static_cast<double>(u.ru_maxrss) / 1024.0);
  lines.push_back(text);
  return lines;
}

void Daemon::drain_notices(const std::function<void(NoticeLevel, const std::string&)>& log) {
  for (NoticeRing* ring : {&rings_->receive_notices, &rings_->imu_notices, &rings_->time_server_notices,
                           &rings_->pipeline_notices, &rings_->recorder_notices, &rings_->dds_notices}) {
    while (Notice* n = ring->front()) {
      log(n->level, n->text.data());
      ring->pop();
    }
  }
}

}  // namespace armap::daemon
