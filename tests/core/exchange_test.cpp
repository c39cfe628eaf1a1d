// Run under ThreadSanitizer in CI (scripts/test builds build-tsan/).
#include "core/exchange.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace falconry {
namespace {

// a value whose parts must always agree: a torn read breaks the relation
struct Checked {
  std::uint64_t n = 0;
  std::array<std::uint64_t, 16> copies{};
  bool consistent() const {
    for (auto c : copies) {
      if (c != n * 7 + 1) return false;
    }
    return true;
  }
  static Checked of(std::uint64_t n) {
    Checked c;
    c.n = n;
    c.copies.fill(n * 7 + 1);
    return c;
  }
};

TEST(TripleBuffer, ReaderGetsWholeValuesInOrderUnderHammering) {
  TripleBuffer<Checked> buffer(Checked::of(0));
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> seen{0};
  std::atomic<std::uint64_t> written{0};
  // the writer goes on until the reader has seen many distinct values, so the
  // two really interleave however the threads are scheduled
  std::thread writer([&] {
    std::uint64_t i = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (seen.load() < 2000 && std::chrono::steady_clock::now() < give_up) {
      ++i;
      buffer.back() = Checked::of(i);
      buffer.publish();
    }
    written.store(i);
    done.store(true);
  });
  std::uint64_t last = 0, updates = 0;
  bool torn = false, backwards = false;
  while (!done.load()) {
    buffer.update();
    const Checked& v = buffer.front();
    if (!v.consistent()) torn = true;
    if (v.n < last) backwards = true;
    if (v.n > last) seen.store(++updates);
    last = v.n;
  }
  writer.join();
  buffer.update();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(buffer.front().n, written.load()) << "the newest value is always reachable";
  EXPECT_GE(updates, 2000u);
}

TEST(TripleBuffer, NoUpdateWithoutAPublish) {
  TripleBuffer<int> b(5);
  EXPECT_FALSE(b.update());
  b.back() = 7;
  EXPECT_FALSE(b.update()) << "written but not published";
  b.publish();
  EXPECT_TRUE(b.update());
  EXPECT_EQ(b.front(), 7);
  EXPECT_FALSE(b.update());
}

TEST(ParameterInbox, EditsArriveWholeAtATickBoundary) {
  struct Gains {
    double k = 100.0, b = 1.0;  // an edit always keeps b = k / 100
  };
  ParameterInbox<Gains> inbox(Gains{});
  std::atomic<bool> done{false};
  std::atomic<int> taken{0};
  std::atomic<int> last{0};
  // the UI edits until the haptic side has taken many edits, however the threads are scheduled
  std::thread ui([&] {
    int i = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (taken.load() < 500 && std::chrono::steady_clock::now() < give_up) {
      ++i;
      inbox.publish(Gains{100.0 + i, (100.0 + i) / 100.0});
    }
    last.store(i);
    done.store(true);
  });
  Gains live;
  bool half_applied = false;
  while (!done.load()) {
    if (inbox.take(live)) taken.fetch_add(1);  // a tick boundary
    if (live.b != live.k / 100.0) half_applied = true;
  }
  ui.join();
  inbox.take(live);
  EXPECT_FALSE(half_applied);
  EXPECT_EQ(live.k, 100.0 + last.load()) << "the last edit wins";
  EXPECT_GE(taken.load(), 500);
  EXPECT_FALSE(inbox.take(live)) << "nothing new";
}

TEST(SpscRing, EverythingPushedIsPoppedOnceInOrder) {
  auto ring = std::make_unique<SpscRing<Checked, 1024>>();
  constexpr std::uint64_t kItems = 300000;
  std::atomic<std::uint64_t> pushed{0};
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (ring->push(Checked::of(i))) ++i;  // a full ring is retried here; the haptic thread would not
    }
    pushed.store(kItems);
  });
  std::uint64_t expected = 0;
  bool bad = false;
  while (expected < kItems) {
    if (auto v = ring->pop()) {
      if (v->n != expected || !v->consistent()) bad = true;
      ++expected;
    }
  }
  producer.join();
  EXPECT_FALSE(bad);
  EXPECT_FALSE(ring->pop().has_value());
}

TEST(SpscRing, AFullRingRefusesAndCounts) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));
  EXPECT_EQ(ring.dropped(), 1u);
  EXPECT_FALSE(ring.try_push(99));
  EXPECT_EQ(ring.dropped(), 1u) << "a try that will be made again is no loss";
  EXPECT_EQ(ring.pop(), 0);
  EXPECT_TRUE(ring.try_push(4));
  EXPECT_EQ(ring.pop(), 1);
}

}  // namespace
}  // namespace falconry
