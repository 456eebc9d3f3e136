// The receive thread's shape, measured (docs/daemon.md "Threads"): both lidars' MSOP sockets in
// one poll loop (what armapd does) against one thread per socket, over loopback with a paced
// sender of 1248-byte datagrams at the rig's rate (750 per lidar per second) and at 10x.
// Per datagram: the receiver's CPU time (its thread clock) and the delay from the kernel's
// receive stamp to the datagram being handled, p50 / p99 / max.
//   lidar_receive_bench [seconds per case, default 3]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <thread>
#include <vector>

#include "armap/daemon/host_clock.hpp"
#include "armap/net/udp_source.hpp"

namespace {

using armap::HostNs;
using armap::daemon::realtime_ns;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

armap::net::UdpBinding binding(int lidar, std::uint16_t port) {
  armap::net::UdpBinding b;
  b.label = "lidar" + std::to_string(lidar);
  b.local_ip = {127, 0, 0, 1};
  b.port = port;
  b.lidar_index = lidar;
  return b;
}

struct Receiver {
  std::vector<HostNs> delays;
  std::uint64_t datagrams = 0;
  double cpu_s = 0;
};

// One thread, the given sockets, until `stop`.
void receive(std::vector<armap::net::UdpBinding> bindings, Receiver& r, const std::atomic<bool>& stop) {
  armap::net::UdpSourceOptions o;
  o.warn = [](std::string_view) {};
  armap::net::UdpSource source(std::move(bindings), o);
  armap::net::DatagramBatch batch(64);
  r.delays.reserve(1 << 20);
  const double cpu0 = thread_cpu_s();
  while (!stop.load(std::memory_order_relaxed)) {
    if (!source.wait_readable(50)) continue;
    batch.clear();
    while (source.next(batch) > 0) {
      const HostNs now = realtime_ns();
      for (const armap::net::Datagram& d : batch) {
        r.delays.push_back(now - d.host_ns);
        ++r.datagrams;
      }
      batch.clear();
    }
  }
  r.cpu_s = thread_cpu_s() - cpu0;
}

void send_paced(std::uint16_t port0, std::uint16_t port1, double per_lidar_hz, double seconds) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  std::vector<std::uint8_t> payload(1248, 0x55);
  sockaddr_in to[2]{};
  for (int i = 0; i < 2; ++i) {
    to[i].sin_family = AF_INET;
    to[i].sin_port = htons(i == 0 ? port0 : port1);
    to[i].sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  // The RS-16 sends in packets ~1.33 ms apart per lidar; two lidars interleave.
  const auto period = std::chrono::duration<double>(1.0 / per_lidar_hz);
  const auto start = std::chrono::steady_clock::now();
  const auto n = static_cast<long>(per_lidar_hz * seconds);
  for (long k = 0; k < n; ++k) {
    std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * k));
    for (const sockaddr_in& t : to) {
      sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<const sockaddr*>(&t), sizeof t);
    }
  }
  close(fd);
}

void report(const char* shape, double hz, std::vector<Receiver>& receivers, double seconds) {
  std::vector<HostNs> all;
  std::uint64_t datagrams = 0;
  double cpu = 0;
  for (Receiver& r : receivers) {
    all.insert(all.end(), r.delays.begin(), r.delays.end());
    datagrams += r.datagrams;
    cpu += r.cpu_s;
  }
  std::sort(all.begin(), all.end());
  const auto q = [&](double f) { return all.empty() ? 0.0 : static_cast<double>(all[static_cast<std::size_t>(f * static_cast<double>(all.size() - 1))]) * 1e-3; };
  std::printf("%-22s %6.0f datagrams/s  got %7llu  cpu %6.2f us/datagram (%5.2f %% of a core)  "
              "stamp->handled p50 %7.1f us  p99 %8.1f us  max %8.1f us\n",
              shape, 2 * hz, static_cast<unsigned long long>(datagrams), datagrams ? cpu / static_cast<double>(datagrams) * 1e6 : 0.0,
              100.0 * cpu / seconds, q(0.5), q(0.99), all.empty() ? 0.0 : static_cast<double>(all.back()) * 1e-3);
}

}  // namespace

int main(int argc, char** argv) {
  // Google Benchmark's listing flag, which the docs test uses to see that a benchmark starts.
  if (argc > 1 && std::string_view(argv[1]) == "--benchmark_list_tests") {
    std::printf("one_loop/1500\nthread_per_lidar/1500\none_loop/15000\nthread_per_lidar/15000\n");
    return 0;
  }
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  if (!(seconds > 0 && seconds <= 600)) {
    std::fprintf(stderr, "usage: lidar_receive_bench [seconds per case, 0 < s <= 600]\n");
    return 2;
  }
  std::uint16_t port = 47100;
  for (const double hz : {750.0, 7500.0}) {
    for (const bool one_loop : {true, false}) {
      const std::uint16_t p0 = port++, p1 = port++;
      std::atomic<bool> stop{false};
      std::vector<Receiver> receivers(one_loop ? 1 : 2);
      std::vector<std::thread> threads;
      if (one_loop) {
        threads.emplace_back(receive, std::vector<armap::net::UdpBinding>{binding(0, p0), binding(1, p1)},
                             std::ref(receivers[0]), std::cref(stop));
      } else {
        threads.emplace_back(receive, std::vector<armap::net::UdpBinding>{binding(0, p0)}, std::ref(receivers[0]),
                             std::cref(stop));
        threads.emplace_back(receive, std::vector<armap::net::UdpBinding>{binding(1, p1)}, std::ref(receivers[1]),
                             std::cref(stop));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));  // sockets bound
      send_paced(p0, p1, hz, seconds);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      stop.store(true);
      for (std::thread& t : threads) t.join();
      report(one_loop ? "one loop, both lidars" : "one thread per lidar", hz, receivers, seconds);
    }
  }
  return 0;
}
