// Bytes an emulated device has sent, each readable from a given time on: how
// the emulators model the bus and the device's reply latency. Fixed capacity,
// no allocation; a full queue drops bytes as a full device buffer would.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/clock.hpp"

namespace falconry::devices {

template <std::size_t kCapacity>
class TimedByteQueue {
 public:
  void push(std::uint8_t byte, Nanos ready) {
    if (size_ == kCapacity) return;
    items_[(head_ + size_) % kCapacity] = Item{byte, ready};
    ++size_;
  }
  template <class Bytes>
  void push_all(const Bytes& bytes, Nanos ready) {
    for (std::uint8_t b : bytes) push(b, ready);
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void clear() { size_ = 0; }
  // when the first byte becomes readable (only when not empty)
  Nanos first_ready() const { return items_[head_].ready; }

  std::size_t ready(Nanos now) const {
    std::size_t n = 0;
    while (n < size_ && items_[(head_ + n) % kCapacity].ready <= now) ++n;
    return n;
  }

  // moves up to `limit` readable bytes into `out`
  std::size_t pop(std::span<std::uint8_t> out, Nanos now, std::size_t limit) {
    const std::size_t n = std::min({ready(now), out.size(), limit});
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = items_[head_].byte;
      head_ = (head_ + 1) % kCapacity;
      --size_;
    }
    return n;
  }

 private:
  struct Item {
    std::uint8_t byte;
    Nanos ready;
  };
  std::array<Item, kCapacity> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

// An emulator's read(): what is readable now, else wait on the clock for the
// first pending byte or the whole timeout. `advance(now)` brings the device's
// simulation up to the clock.
template <class Queue, class Advance>
std::size_t emulated_read(Queue& queue, Clock& clock, std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                          std::size_t limit, Advance&& advance) {
  Nanos now = clock.now();
  advance(now);
  if (queue.ready(now) == 0 && timeout.count() > 0) {
    Nanos until = now + timeout;
    if (!queue.empty()) until = std::min(until, queue.first_ready());
    clock.sleep_until(until);
    now = clock.now();
    advance(now);
  }
  return queue.pop(buffer, now, limit);
}

}  // namespace falconry::devices
