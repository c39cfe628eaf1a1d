// A network's faults, injected on a link in the process: added delay,
// jitter, loss (in bursts or alone) and reordering, each packet's fate drawn
// from a seeded generator, so a run on the simulated clock is the same every
// time. It sits on top of whatever carries the packets (DDS, or nothing: both
// ends in one process).
//
// The distributions (stated, as a network emulator's would be):
//   delay     every packet: delay_s
//   jitter    and an extra delay drawn from an exponential distribution of
//             mean jitter_s (a queue's long tail; packets overtake each other
//             when it exceeds their spacing)
//   loss      a two-state Gilbert channel whose bad state loses every packet:
//             a fraction `loss` of packets lost in runs of mean length
//             loss_burst (1: each packet on its own, Bernoulli)
//   reorder   a fraction `reorder` of packets held back reorder_s more, so
//             the next ones overtake them
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/clock.hpp"

namespace falconry::engine {

struct Impairment {
  double delay_s = 0.0;
  double jitter_s = 0.0;
  double loss = 0.0;        // 0..1
  double loss_burst = 1.0;  // packets, >= 1
  double reorder = 0.0;     // 0..1
  double reorder_s = 0.005;
  std::uint64_t seed = 1;
  bool any() const { return delay_s > 0.0 || jitter_s > 0.0 || loss > 0.0 || reorder > 0.0; }
  // "none", or "delay 20 ms, jitter 2 ms (exponential), loss 1 % (bursts of 3), reorder 0.5 % by 5 ms"
  std::string describe() const;
  // what is out of range, named by its flag; empty when sound
  std::string check() const;
};

// One direction of a link through an Impairment: push a packet as it is
// sent, deliver() the ones due. Holds at most `capacity` packets in flight
// (allocated once; one more is lost and counted as an overflow).
template <class Packet>
class ImpairedPipe {
 public:
  explicit ImpairedPipe(const Impairment& impairment, std::uint64_t stream = 0, std::size_t capacity = 4096)
      : im_(impairment), rng_(impairment.seed * 0x9E3779B97F4A7C15ull + stream), capacity_(capacity) {
    flight_.reserve(capacity);
    const double burst = std::max(1.0, im_.loss_burst);
    leave_bad_ = 1.0 / burst;
    const double l = std::clamp(im_.loss, 0.0, 0.999);
    enter_bad_ = l * leave_bad_ / (1.0 - l);
  }

  // the packet as it is sent at `now`: false when it is lost
  bool push(const Packet& packet, Nanos now) {
    ++sent_;
    if (im_.loss > 0.0) {
      bad_ = uniform_(rng_) < (bad_ ? 1.0 - leave_bad_ : enter_bad_);
      if (bad_) {
        ++lost_;
        return false;
      }
    }
    double extra = im_.delay_s;
    if (im_.jitter_s > 0.0) extra += std::exponential_distribution<double>(1.0 / im_.jitter_s)(rng_);
    if (im_.reorder > 0.0 && uniform_(rng_) < im_.reorder) {
      extra += im_.reorder_s;
      ++held_back_;
    }
    if (flight_.size() >= capacity_) {
      ++overflowed_;
      return false;
    }
    const Flight f{now + from_seconds(extra), order_++, packet};
    // kept in the order they arrive: by due time, then by the order sent
    auto at = std::upper_bound(flight_.begin(), flight_.end(), f, [](const Flight& a, const Flight& b) {
      return a.due < b.due || (a.due == b.due && a.order < b.order);
    });
    flight_.insert(at, f);
    return true;
  }

  // every packet due by `now`, in the order they arrive, to `receive(packet)`
  template <class Receive>
  std::size_t deliver(Nanos now, Receive&& receive) {
    std::size_t n = 0;
    while (n < flight_.size() && flight_[n].due <= now) receive(flight_[n++].packet);
    flight_.erase(flight_.begin(), flight_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }

  std::uint64_t sent() const { return sent_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t held_back() const { return held_back_; }
  std::uint64_t overflowed() const { return overflowed_; }
  std::size_t in_flight() const { return flight_.size(); }

 private:
  struct Flight {
    Nanos due;
    std::uint64_t order;
    Packet packet;
  };
  Impairment im_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::size_t capacity_;
  std::vector<Flight> flight_;
  double enter_bad_ = 0.0, leave_bad_ = 1.0;
  bool bad_ = false;
  std::uint64_t order_ = 0, sent_ = 0, lost_ = 0, held_back_ = 0, overflowed_ = 0;
};

}  // namespace falconry::engine
