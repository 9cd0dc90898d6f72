// link_emulator: a network link with delay, jitter, loss and outages between two TUN devices,
// for two-host tests on one machine without netem. It opens TUN devices A and B (layer 3, no
// packet info); the caller moves them into two network namespaces and gives them addresses.
// Every IP packet read from one is written to the other after delay +- jitter (uniform; order
// kept, as on one link), unless lost (Bernoulli per packet) or the link is down. SIGUSR1 starts
// an outage of --outage s; SIGINT/SIGTERM stop it, printing the packet counters.
//
//   link_emulator --tun-a lwtun_s --tun-b lwtun_e --delay-ms 5 --jitter-ms 1 --loss 0.01
//                 [--outage 2] [--seed 1]
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
std::atomic<bool> g_outage_request{false};
void OnStop(int) { g_stop = true; }
void OnOutage(int) { g_outage_request = true; }

int OpenTun(const std::string& name) {
  const int fd = open("/dev/net/tun", O_RDWR | O_NONBLOCK);
  if (fd < 0) throw std::runtime_error("cannot open /dev/net/tun: " + std::string(strerror(errno)));
  ifreq ifr{};
  ifr.ifr_flags = IFF_TUN | IFF_NO_PI;
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", name.c_str());
  if (ioctl(fd, TUNSETIFF, &ifr) < 0) {
    throw std::runtime_error("TUNSETIFF " + name + ": " + strerror(errno));
  }
  return fd;
}

struct Packet {
  Clock::time_point release;
  std::vector<char> bytes;
};

// One direction of the link.
struct Direction {
  const char* name;
  int in_fd, out_fd;
  std::deque<Packet> queue;
  Clock::time_point last_release{};
  unsigned long forwarded = 0, lost = 0, dropped_down = 0;
  // How late packets left, behind their release time (the emulator's own wake-up delay,
  // which adds to the emulated delay): 0.1 ms bins up to 200 ms, the last one open.
  std::vector<unsigned long> late_bins = std::vector<unsigned long>(2001, 0);
  double late_max_ms = 0.0;

  void AddLateness(double ms) {
    late_bins[std::min<size_t>(late_bins.size() - 1, static_cast<size_t>(ms / 0.1))] += 1;
    late_max_ms = std::max(late_max_ms, ms);
  }
  // Upper edge of the bin holding quantile q, ms.
  double LatenessQuantileMs(double q) const {
    unsigned long total = 0, cum = 0;
    for (unsigned long n : late_bins) total += n;
    for (size_t i = 0; i < late_bins.size(); ++i) {
      cum += late_bins[i];
      if (total > 0 && cum >= q * total) return std::min(late_max_ms, 0.1 * (i + 1));
    }
    return late_max_ms;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"link_emulator: delay, jitter, loss and outages between two TUN devices"};
  std::string tun_a, tun_b;
  double delay_ms = 0.0, jitter_ms = 0.0, loss = 0.0, outage_s = 2.0;
  unsigned seed = 1;
  app.add_option("--tun-a", tun_a, "TUN device A (created)")->required();
  app.add_option("--tun-b", tun_b, "TUN device B (created)")->required();
  app.add_option("--delay-ms", delay_ms, "one-way delay, ms")->check(CLI::Range(0.0, 10000.0));
  app.add_option("--jitter-ms", jitter_ms, "uniform jitter +- this, ms")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--loss", loss, "loss probability per packet and direction")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--outage", outage_s, "length of the outage SIGUSR1 starts, s")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--seed", seed, "random seed");
  CLI11_PARSE(app, argc, argv);
  if (jitter_ms > delay_ms) {
    std::fprintf(stderr, "link_emulator: --jitter-ms %g must not exceed --delay-ms %g\n", jitter_ms,
                 delay_ms);
    return 2;
  }
  try {
    const int fa = OpenTun(tun_a), fb = OpenTun(tun_b);
    std::signal(SIGINT, OnStop);
    std::signal(SIGTERM, OnStop);
    std::signal(SIGUSR1, OnOutage);
    prctl(PR_SET_TIMERSLACK, 1UL);  // wake-ups on time to the microsecond, not +50 us
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    Direction dirs[2] = {{"a->b", fa, fb, {}, {}, 0, 0, 0}, {"b->a", fb, fa, {}, {}, 0, 0, 0}};
    Clock::time_point down_until{};
    std::vector<char> buf(65536);
    std::printf("link_emulator: %s <-> %s, delay %g ms +- %g ms, loss %g, outage %g s on SIGUSR1\n",
                tun_a.c_str(), tun_b.c_str(), delay_ms, jitter_ms, loss, outage_s);
    std::fflush(stdout);
    while (!g_stop) {
      auto now = Clock::now();
      if (g_outage_request.exchange(false)) {
        down_until = now + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(outage_s));
        std::printf("link_emulator: link down for %g s\n", outage_s);
        std::fflush(stdout);
      }
      // Wait for input or the next release, whichever is first (at most 10 ms; ppoll's
      // timeout has microsecond resolution, so sub-millisecond delays stay accurate).
      auto wait =
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::milliseconds(10));
      for (const Direction& d : dirs) {
        if (d.queue.empty()) continue;
        wait = std::min(wait, std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  d.queue.front().release - now));
      }
      if (wait.count() < 0) wait = std::chrono::nanoseconds(0);
      timespec ts{static_cast<time_t>(wait.count() / 1000000000),
                  static_cast<long>(wait.count() % 1000000000)};
      pollfd fds[2] = {{fa, POLLIN, 0}, {fb, POLLIN, 0}};
      ppoll(fds, 2, &ts, nullptr);
      now = Clock::now();
      const bool down = now < down_until;
      for (Direction& d : dirs) {
        for (;;) {
          const ssize_t n = read(d.in_fd, buf.data(), buf.size());
          if (n <= 0) break;
          if (down) {
            ++d.dropped_down;
            continue;
          }
          if (loss > 0.0 && uni(rng) < loss) {
            ++d.lost;
            continue;
          }
          const double ms = delay_ms + jitter_ms * (2.0 * uni(rng) - 1.0);
          auto release = now + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double, std::milli>(ms));
          if (release < d.last_release) release = d.last_release;  // one link: order kept
          d.last_release = release;
          d.queue.push_back(Packet{release, std::vector<char>(buf.begin(), buf.begin() + n)});
        }
        while (!d.queue.empty() && d.queue.front().release <= now) {
          const Packet& p = d.queue.front();
          if (write(d.out_fd, p.bytes.data(), p.bytes.size()) > 0) ++d.forwarded;
          d.AddLateness(std::chrono::duration<double, std::milli>(now - p.release).count());
          d.queue.pop_front();
        }
      }
    }
    for (const Direction& d : dirs) {
      std::printf(
          "link_emulator: %s forwarded %lu, lost %lu, dropped while down %lu; released late "
          "by p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
          d.name, d.forwarded, d.lost, d.dropped_down, d.LatenessQuantileMs(0.5),
          d.LatenessQuantileMs(0.99), d.late_max_ms);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_emulator: %s\n", e.what());
    return 1;
  }
  return 0;
}
