// Lock-free single-writer structures between the haptic thread and the rest:
// a triple buffer for "the newest value" (haptic -> UI snapshots, UI -> haptic
// parameter sets) and a bounded SPSC ring for "every value" (recording).
// Neither side ever waits for the other; both are wait-free.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace falconry {

// One writer, one reader. The writer fills back() and publishes it; the reader
// takes the newest published value, if any, and reads front(). Values are
// never torn and the writer never blocks.
template <class T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  explicit TripleBuffer(const T& initial) { slots_.fill(initial); }

  // writer side
  T& back() { return slots_[back_]; }
  void publish() { back_ = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel) & kIndex; }

  // reader side: true when a newer value than front() was taken
  bool update() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  const T& front() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::uint8_t back_ = 0;   // writer's
  std::uint8_t front_ = 2;  // reader's
  std::atomic<std::uint8_t> middle_{1};
};

// UI -> haptic: a parameter set (gains) published whole by the UI and taken by
// the haptic thread at a tick boundary, so a tick never sees half of an edit.
template <class Params>
class ParameterInbox {
 public:
  explicit ParameterInbox(const Params& initial) : buffer_(initial) {}
  // UI thread
  void publish(const Params& p) {
    buffer_.back() = p;
    buffer_.publish();
  }
  // haptic thread, at the start of a tick: true when `live` was replaced
  bool take(Params& live) {
    if (!buffer_.update()) return false;
    live = buffer_.front();
    return true;
  }

 private:
  TripleBuffer<Params> buffer_;
};

// Bounded single-producer single-consumer queue. push() fails (and counts
// the loss) when full instead of waiting; try_push() fails without counting,
// for a producer that waits and tries again.
template <class T, std::size_t kCapacity>
class SpscRing {
  static_assert((kCapacity & (kCapacity - 1)) == 0, "capacity must be a power of two");

 public:
  bool push(const T& value) {
    if (try_push(value)) return true;
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  bool try_push(const T& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == kCapacity) return false;
    slots_[head & (kCapacity - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  std::optional<T> pop() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return std::nullopt;
    T value = slots_[tail & (kCapacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return value;
  }

  std::size_t size() const { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  static constexpr std::size_t capacity() { return kCapacity; }

 private:
  std::array<T, kCapacity> slots_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace falconry
