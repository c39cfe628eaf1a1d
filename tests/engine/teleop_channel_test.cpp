#include "engine/teleop_channel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/link_impairment.hpp"

namespace falconry::engine {
namespace {

constexpr double kTick = 1e-3;
Nanos tick_time(int tick) { return Nanos{std::int64_t(tick) * 1'000'000}; }

PacketStamp packet_stamp(std::uint64_t seq, Nanos sent, std::uint64_t session = 1) {
  PacketStamp s;
  s.session = session;
  s.seq = seq;
  s.sent = sent;
  return s;
}

TEST(LinkMonitor, CountsWhatWasSkippedAndDropsWhatCameLate) {
  LinkMonitor m(std::chrono::milliseconds(50));
  EXPECT_TRUE(m.down(tick_time(0)));
  EXPECT_FALSE(m.ever());
  using A = LinkMonitor::Arrival;
  EXPECT_EQ(m.arrive(packet_stamp(1, tick_time(0)), tick_time(1)), A::kNewSession);
  EXPECT_EQ(m.arrive(packet_stamp(2, tick_time(1)), tick_time(2)), A::kUse);
  // 3 and 4 are late: 5 overtakes them
  EXPECT_EQ(m.arrive(packet_stamp(5, tick_time(4)), tick_time(5)), A::kUse);
  EXPECT_EQ(m.lost(), 2u);
  EXPECT_EQ(m.arrive(packet_stamp(3, tick_time(2)), tick_time(6)), A::kLate);
  EXPECT_EQ(m.reordered(), 1u);
  EXPECT_EQ(m.lost(), 1u);  // 3 came after all: only 4 is missing
  EXPECT_EQ(m.newest().seq, 5u);
  EXPECT_EQ(m.received(), 4u);
}

TEST(LinkMonitor, FollowsOneEndIgnoresASecondAndTakesARestartedOneOnceTheFirstIsGone) {
  using A = LinkMonitor::Arrival;
  LinkMonitor m(std::chrono::milliseconds(50));
  for (int k = 1; k <= 100; ++k) ASSERT_NE(m.arrive(packet_stamp(k, tick_time(k), 11), tick_time(k)), A::kForeign);
  // a second end on the same topics while the first is up: not followed
  EXPECT_EQ(m.arrive(packet_stamp(1, tick_time(101), 22), tick_time(101)), A::kForeign);
  EXPECT_EQ(m.arrive(packet_stamp(101, tick_time(101), 11), tick_time(101)), A::kUse);
  EXPECT_EQ(m.foreign(), 1u);
  EXPECT_EQ(m.peer_session(), 11u);
  // the first end stops; after the deadline its successor (counting from 1 again) is taken up
  EXPECT_EQ(m.arrive(packet_stamp(1, tick_time(140), 33), tick_time(140)), A::kForeign);
  EXPECT_EQ(m.arrive(packet_stamp(1, tick_time(160), 33), tick_time(160)), A::kNewSession);
  EXPECT_EQ(m.arrive(packet_stamp(2, tick_time(161), 33), tick_time(161)), A::kUse);
  EXPECT_FALSE(m.down(tick_time(161)));
  EXPECT_EQ(m.sessions(), 2u);
  EXPECT_EQ(m.lost(), 0u);
  EXPECT_EQ(m.newest().seq, 2u);
}

// a master's channel settings, and a sample its device reads
ChannelSettings master_settings(ChannelKind kind, double ramp_s) {
  ChannelSettings cs;
  cs.kind = kind;
  cs.ramp_s = ramp_s;
  return cs;
}
devices::DeviceSample valid_sample() {
  devices::DeviceSample s;
  s.valid = true;
  return s;
}

TEST(MasterEndpoint, ARestartedSlaveIsFeltAgainAndItsBooksStartFromNothing) {
  MasterEndpoint m(master_settings(ChannelKind::kTdpa, 0.0));
  const devices::DeviceSample s = valid_sample();
  auto run = [&](int from, int to, std::uint64_t session, double energy_in) {
    SlavePacket p;
    p.stamp.session = session;
    p.stamp.peer_session = m.session();
    p.force_N = Vec3(1, 0, 0);
    p.channel.energy_in_J = energy_in;
    for (int k = from; k < to; ++k) {
      p.stamp.seq = static_cast<std::uint64_t>(k - from + 1);
      p.stamp.sent = tick_time(k);
      m.receive(p, tick_time(k));
      m.rendered(m.tick(s, 3, tick_time(k), kTick));
    }
  };
  run(0, 1000, 5, 7.0);
  EXPECT_DOUBLE_EQ(m.energy().remote_in_J, 7.0);
  // silence past the deadline, then a new slave counting from 1
  for (int k = 1000; k < 1100; ++k) m.rendered(m.tick(s, 3, tick_time(k), kTick));
  EXPECT_TRUE(m.link_down(tick_time(1099)));
  run(1100, 1200, 6, 0.5);
  EXPECT_FALSE(m.link_down(tick_time(1199)));
  EXPECT_EQ(m.monitor().sessions(), 2u);
  EXPECT_EQ(m.monitor().reordered(), 0u);
  // the new slave's energy alone, not the old one's 7 J
  EXPECT_DOUBLE_EQ(m.energy().remote_in_J, 0.5);
  // and a packet of a slave that follows another master is not used at all: no budget, no force
  SlavePacket stray;
  stray.stamp.session = 6;
  stray.stamp.peer_session = m.session() + 1;
  stray.stamp.seq = 1000;
  stray.channel.energy_in_J = 99.0;
  m.receive(stray, tick_time(1200));
  EXPECT_DOUBLE_EQ(m.energy().remote_in_J, 0.5);
  EXPECT_EQ(m.not_followed(), 1u);
}

// A second master on a pair's topics: the slave's packets name the master it
// follows, so the second one feels nothing of them, counts them and shows it.
TEST(MasterEndpoint, ASecondMasterFeelsNothingOfASlaveThatFollowsAnother) {
  MasterEndpoint second(master_settings(ChannelKind::kDirect, 0.0));
  const devices::DeviceSample s = valid_sample();
  SlavePacket p;
  p.stamp.session = 5;
  p.stamp.peer_session = second.session() + 1;  // the first master's
  p.force_N = Vec3(2, 0, 0);
  Wrench felt;
  for (int k = 0; k < 500; ++k) {
    p.stamp.seq = static_cast<std::uint64_t>(k + 1);
    p.stamp.sent = tick_time(k);
    second.receive(p, tick_time(k));
    felt = second.tick(s, 3, tick_time(k), kTick);
    second.rendered(felt);
    ASSERT_EQ(felt.force_N, Vec3::Zero()) << "tick " << k;
  }
  EXPECT_EQ(second.not_followed(), 500u);
  EXPECT_FALSE(second.monitor().ever());
  const LinkFigures f = link_figures(second, tick_time(500));
  EXPECT_EQ(f.not_followed, 500u);
}

TEST(LinkMonitor, AConstantTransitHasNoJitterAndAVaryingOneHasSome) {
  LinkMonitor steady, varying;
  for (int k = 1; k <= 200; ++k) {
    steady.arrive(packet_stamp(k, tick_time(k)), tick_time(k + 7));
    varying.arrive(packet_stamp(k, tick_time(k)), tick_time(k + 7 + (k % 2) * 2));  // 7 ms and 9 ms in turn
  }
  EXPECT_DOUBLE_EQ(steady.jitter_s(), 0.0);
  // RFC 3550's J converges on the mean |D|: 2 ms
  EXPECT_NEAR(varying.jitter_s(), 2e-3, 1e-5);
}

TEST(LinkMonitor, TheRoundTripLeavesOutWhatTheOtherEndHeld) {
  LinkMonitor m;
  PacketStamp back = packet_stamp(1, tick_time(100));
  back.echo_seq = 7;
  back.echo_sent = tick_time(10);  // ours, sent at 10 ms
  back.echo_held = std::chrono::milliseconds(3);
  m.arrive(back, tick_time(30));
  m.echo(back, tick_time(30));
  EXPECT_NEAR(m.round_trip_s(), 17e-3, 1e-12);
  EXPECT_NEAR(m.delay_s(), 8.5e-3, 1e-12);
}

// A stalled process wakes to a queue of samples two seconds old, taken all
// at once: none of them is a sign the other end lives now, so the link stays
// down (the slave holds its pose, the master renders nothing) until a fresh
// one comes. A transit that creeps up as two clocks drift apart is not that.
TEST(LinkMonitor, SamplesHeldPastTheDeadlineOnTheirWayDoNotBringTheLinkUp) {
  using A = LinkMonitor::Arrival;
  LinkMonitor m(std::chrono::milliseconds(50));
  const Nanos offset = std::chrono::seconds(1000);  // the other end's clock, far from ours
  int seq = 0;
  for (int k = 0; k < 100; ++k) m.arrive(packet_stamp(++seq, tick_time(k) - offset), tick_time(k) + Nanos{500'000});
  // stalled from 100 ms to 2.1 s: the queue's 64 samples, sent from 100 ms on, taken at 2.1 s
  const Nanos woke = tick_time(2100);
  for (int k = 100; k < 164; ++k) EXPECT_EQ(m.arrive(packet_stamp(++seq, tick_time(k) - offset), woke), A::kLate);
  EXPECT_TRUE(m.down(woke));
  EXPECT_EQ(m.reordered(), 64u);
  // the other end's own samples since, sent at 2.1 s, come in 0.5 ms as before: the link is up
  seq += 1935;  // the ones that did not fit the queue, sent and lost
  EXPECT_EQ(m.arrive(packet_stamp(++seq, tick_time(2100) - offset), tick_time(2100) + Nanos{500'000}), A::kUse);
  EXPECT_FALSE(m.down(tick_time(2101)));
  EXPECT_EQ(m.lost(), 1935u);
  // ten minutes of clocks drifting apart 50 ppm (30 ms in all): every sample is used
  LinkMonitor drifting(std::chrono::milliseconds(50));
  for (int k = 0; k < 600'000; k += 10) {
    const Nanos drift{static_cast<std::int64_t>(50e-6 * 1e6 * k)};  // 50 ppm of k ms, in ns
    EXPECT_NE(drifting.arrive(packet_stamp(k + 1, tick_time(k)), tick_time(k) + Nanos{500'000} + drift), A::kLate)
        << "at " << k << " ms";
  }
  EXPECT_EQ(drifting.reordered(), 0u);
}

TEST(LinkMonitor, IsDownPastItsDeadlineAndCountsEachDrop) {
  LinkMonitor m(std::chrono::milliseconds(50));
  m.arrive(packet_stamp(1, tick_time(0)), tick_time(0));
  m.watch(tick_time(50));
  EXPECT_FALSE(m.down(tick_time(50)));
  m.watch(tick_time(51));
  EXPECT_TRUE(m.down(tick_time(51)));
  m.watch(tick_time(60));
  EXPECT_EQ(m.drops(), 1u);
  m.arrive(packet_stamp(2, tick_time(70)), tick_time(70));
  m.watch(tick_time(70));
  EXPECT_FALSE(m.down(tick_time(70)));
  m.watch(tick_time(200));
  EXPECT_EQ(m.drops(), 2u);
}

TEST(ImpairedPipe, DelaysEveryPacketByTheDelayAndKeepsTheirOrder) {
  Impairment im;
  im.delay_s = 0.020;
  ImpairedPipe<int> pipe(im);
  std::vector<std::pair<int, int>> got;  // (packet, tick it arrived)
  for (int k = 0; k < 100; ++k) {
    pipe.push(k, tick_time(k));
    pipe.deliver(tick_time(k), [&](int p) { got.emplace_back(p, k); });
  }
  ASSERT_EQ(got.size(), 80u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].first, static_cast<int>(i));
    EXPECT_EQ(got[i].second, static_cast<int>(i) + 20);
  }
}

TEST(ImpairedPipe, LosesTheStatedFractionInBurstsOfTheStatedLength) {
  Impairment im;
  im.loss = 0.1;
  im.loss_burst = 4.0;
  ImpairedPipe<int> pipe(im);
  constexpr int kN = 200000;
  int runs = 0;
  bool last_lost = false;
  for (int k = 0; k < kN; ++k) {
    const bool lost = !pipe.push(k, tick_time(k));
    pipe.deliver(tick_time(k), [](int) {});
    runs += lost && !last_lost;
    last_lost = lost;
  }
  const double fraction = double(pipe.lost()) / kN;
  EXPECT_NEAR(fraction, 0.1, 0.01);
  EXPECT_NEAR(double(pipe.lost()) / runs, 4.0, 0.3);
}

TEST(ImpairedPipe, JitterIsExponentialWithTheStatedMeanAndReordersPackets) {
  Impairment im;
  im.jitter_s = 0.002;
  ImpairedPipe<std::pair<int, Nanos>> pipe(im);
  double sum = 0.0;
  int n = 0, overtaken = 0, last = -1;
  for (int k = 0; k < 20000; ++k) {
    pipe.push({k, tick_time(k)}, tick_time(k));
    pipe.deliver(tick_time(k), [&](const std::pair<int, Nanos>& p) {
      // delivered on the tick at or after it was due: the extra delay, to a tick
      sum += to_seconds(tick_time(k) - p.second);
      ++n;
      overtaken += p.first < last;
      last = std::max(last, p.first);
    });
  }
  // the mean extra delay, rounded up to the next tick: 2 ms + about half a tick
  EXPECT_NEAR(sum / n, 0.0025, 0.0003);
  EXPECT_GT(overtaken, 100);
}

TEST(ImpairedPipe, TheSameSeedGivesTheSameFateToEveryPacket) {
  Impairment im;
  im.jitter_s = 0.003;
  im.loss = 0.05;
  im.reorder = 0.02;
  auto run = [&](std::uint64_t seed) {
    Impairment i = im;
    i.seed = seed;
    ImpairedPipe<int> pipe(i);
    std::vector<std::pair<int, int>> got;
    for (int k = 0; k < 5000; ++k) {
      pipe.push(k, tick_time(k));
      pipe.deliver(tick_time(k), [&](int p) { got.emplace_back(p, k); });
    }
    return got;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

TEST(Impairment, SaysWhatItDoesAndRefusesWhatIsOutOfRange) {
  Impairment im;
  EXPECT_EQ(im.describe(), "none");
  im.delay_s = 0.02;
  im.loss = 0.01;
  im.loss_burst = 3;
  EXPECT_EQ(im.describe(), "delay 20 ms, loss 1 % (bursts of 3)");
  EXPECT_TRUE(im.check().empty());
  im.loss = 1.5;
  EXPECT_NE(im.check().find("--loss"), std::string::npos);
  im.loss = 0.0;
  im.jitter_s = std::nan("");
  EXPECT_NE(im.check().find("--jitter-ms"), std::string::npos);
}

TEST(WaveReceiver, AHeldWaveNeverCarriesMoreThanArrived) {
  WaveReceiver r;
  r.arrive({1, 0, 0, 0, 0, 0}, kTick);
  const auto first = r.take(kTick);
  EXPECT_DOUBLE_EQ(first[0], 1.0);
  // nothing new: the held wave has no energy left to carry
  const auto held = r.take(kTick);
  EXPECT_DOUBLE_EQ(held[0], 0.0);
  EXPECT_LE(r.used_J(), r.received_J() + 1e-15);
  // two samples' worth arrive in one: the one held next has its part of it
  r.arrive({1, 0, 0, 0, 0, 0}, 2 * kTick);
  EXPECT_DOUBLE_EQ(r.take(kTick)[0], 1.0);
  EXPECT_DOUBLE_EQ(r.take(kTick)[0], 1.0);
  EXPECT_DOUBLE_EQ(r.take(kTick)[0], 0.0);
}

TEST(Channel, ParsesItsNames) {
  ChannelKind k{};
  EXPECT_TRUE(parse_channel("wave", k));
  EXPECT_EQ(k, ChannelKind::kWave);
  EXPECT_STREQ(to_string(ChannelKind::kTdpa), "tdpa");
  EXPECT_FALSE(parse_channel("TDPA", k));
  EXPECT_FALSE(parse_channel("", k));
}

// --- the closed loop, in one dimension ---
//
// The master: a grip of 0.15 kg held by a hand (a spring of 300 N/m and a
// damper of 4 N s/m toward a slow reach of 10 mm, then held), integrated
// finely between the 1 kHz ticks. The slave: a stiff wall at 4 mm in the
// master's units (2000 N/m) against the channel's pose command. A link of
// `delay` each way between them. Returns what the master's port handed the
// hand beyond what it took (the largest fall of its count) and the largest
// force displayed.
struct LoopResult {
  double handed_J = 0.0;
  double peak_force_N = 0.0;
  double deepest_m = 0.0;  // the command's furthest into the wall
  double free_drag_N = 0.0;  // the largest force displayed before the command meets the wall
  // the TDPA's controller: the most force it took away in a tick, and the ticks it took more than 0.05 N
  double held_back_N = 0.0;
  int held_back_ticks = 0;
};

// what the loop's hand does besides the reach, and what the master's encoders see
struct LoopOptions {
  double quantum_m = 0.0;     // the master's position read in counts of this (0: exactly)
  double withdraw_at_s = -1;  // from here the hand's target goes back to 0 over 3 s (-1: held)
  // the TDPA's reservoirs, if not ChannelSettings' own
  double reservoir_J = -1, reservoir_rotation_J = -1;
};

LoopResult wall_across_link(ChannelKind kind, double delay_s, double seconds = 6.0, const LoopOptions& o = {}) {
  ChannelSettings cs;
  cs.kind = kind;
  cs.ramp_s = 0.0;
  if (o.reservoir_J >= 0) cs.tdpa_reservoir_J = o.reservoir_J;
  if (o.reservoir_rotation_J >= 0) cs.tdpa_reservoir_rotation_J = o.reservoir_rotation_J;
  MasterEndpoint master(cs);
  SlaveEndpoint slave(cs);
  Impairment im;
  im.delay_s = delay_s;
  ImpairedPipe<MasterPacket> to_slave(im, 1);
  ImpairedPipe<SlavePacket> to_master(im, 2);
  constexpr double kMass = 0.15, kHandK = 300.0, kHandB = 4.0, kWallAt = 0.004, kWallK = 500.0;
  double x = 0.0, v = 0.0;
  double count = 0.0, best = 0.0;
  Vec3 held = Vec3::Zero();
  LoopResult r;
  const int ticks = static_cast<int>(seconds / kTick);
  for (int k = 0; k < ticks; ++k) {
    const Nanos now = tick_time(k);
    to_master.deliver(now, [&](const SlavePacket& p) { master.receive(p, now); });
    devices::DeviceSample s;
    s.valid = true;
    s.position_m = Vec3(o.quantum_m > 0.0 ? o.quantum_m * std::round(x / o.quantum_m) : x, 0, 0);
    s.velocity_m_s = Vec3(v, 0, 0);
    const Wrench w = master.tick(s, 3, now, kTick);
    master.rendered(w);
    r.held_back_N = std::max(r.held_back_N, master.held_back_N());
    r.held_back_ticks += master.held_back_N() > 0.05;
    to_slave.push(master.outgoing(), now);
    to_slave.deliver(now, [&](const MasterPacket& p) { slave.receive(p, now); });
    const devices::DeviceSample& c = slave.command(now, kTick);
    if (c.valid) {
      const double into = c.position_m.x() - kWallAt;
      r.deepest_m = std::max(r.deepest_m, into);
      const Vec3 f(into > 0.0 ? -kWallK * into : 0.0, 0, 0);
      slave.returned(Wrench{f, Vec3::Zero()}, c.position_m, Eigen::Quaterniond::Identity(), {}, 0, now, kTick);
      to_master.push(slave.outgoing(), now);
    }
    held = w.force_N;
    if (r.deepest_m <= 0.0) r.free_drag_N = std::max(r.free_drag_N, std::abs(held.x()));
    r.peak_force_N = std::max(r.peak_force_N, std::abs(held.x()));
    // the grip over the next period, the force held
    const double t = k * kTick;
    double target = 0.010 * std::min(1.0, t / 2.0);
    if (o.withdraw_at_s >= 0.0 && t > o.withdraw_at_s) target = 0.010 * std::max(0.0, 1.0 - (t - o.withdraw_at_s) / 3.0);
    const double x0 = x;
    for (int i = 0; i < 20; ++i) {
      const double h = kTick / 20;
      const double a = (held.x() + kHandK * (target - x) - kHandB * v) / kMass;
      v += a * h;
      x += v * h;
    }
    count -= held.x() * (x - x0);
    best = std::max(best, count);
    r.handed_J = std::max(r.handed_J, best - count);
  }
  return r;
}

TEST(ChannelClosedLoop, DirectCouplingThroughADelayHandsTheHandEnergyAndTheOthersDoNot) {
  // no delay: the wall is felt, nothing to speak of is handed back
  const LoopResult none = wall_across_link(ChannelKind::kDirect, 0.0);
  EXPECT_LT(none.handed_J, 2e-3);
  EXPECT_GT(none.peak_force_N, 0.8);
  // 30 ms each way: the wall pushes back on where the hand was 60 ms ago, and bounces it
  const LoopResult late = wall_across_link(ChannelKind::kDirect, 0.030);
  EXPECT_GT(late.handed_J, 20 * none.handed_J + 0.02);
  for (ChannelKind k : {ChannelKind::kTdpa, ChannelKind::kWave}) {
    SCOPED_TRACE(to_string(k));
    const LoopResult r = wall_across_link(k, 0.030);
    EXPECT_LT(r.handed_J, 0.1 * late.handed_J);
    EXPECT_LT(r.handed_J, 5e-3);
    // and the wall is still there: it holds the command off, and is felt
    EXPECT_GT(r.peak_force_N, 0.5);
  }
}

TEST(ChannelClosedLoop, TheTdpaDoesNotRattleAHandWithdrawingFromAContactOverAShortLink) {
  // The hand reaches into the wall (1.1 N), holds, and withdraws over 3 s,
  // read in counts of 20 um (about a Falcon's at its grip), a 1 ms round
  // trip. Counted against the encoders' steps, each count the wall pushed
  // the hand out by was a debt the controller paid by taking the force away
  // (pulses of 1.6 N, one per count); counted against the port's rate, the
  // debt is the energy on its way back from the slave, a round trip's worth,
  // which the reservoir covers. Without it, the controller still holds some
  // force back.
  LoopOptions o;
  o.quantum_m = 20e-6;
  o.withdraw_at_s = 3.0;
  o.reservoir_J = o.reservoir_rotation_J = 0.0;
  const LoopResult bare = wall_across_link(ChannelKind::kTdpa, 0.0005, 7.0, o);
  EXPECT_GT(bare.held_back_N, 0.07);
  // with ChannelSettings' reservoirs the wall is felt as it is
  o.reservoir_J = o.reservoir_rotation_J = -1;
  const LoopResult kept = wall_across_link(ChannelKind::kTdpa, 0.0005, 7.0, o);
  EXPECT_LT(kept.held_back_N, 0.05);
  EXPECT_GT(kept.peak_force_N, 1.0);
  // what the hand was handed back is the wall's own stored energy (the
  // direct channel's, which does not hold back) and no more than the
  // reservoir beyond it
  const LoopResult direct = wall_across_link(ChannelKind::kDirect, 0.0005, 7.0, o);
  EXPECT_GT(direct.handed_J, 1e-3);
  EXPECT_LT(kept.handed_J, direct.handed_J + ChannelSettings{}.tdpa_reservoir_J);
}

TEST(ChannelClosedLoop, TheTdpaReservoirAddsAtMostItselfToWhatALongDelayHandsTheHand) {
  // 30 ms each way against the wall: the channel generates energy. With the
  // reservoirs the channel may hand out at most both ports' (the master's,
  // and the slave's, which lets the command go further and the wall give
  // back more) beyond what it hands out without
  const LoopResult bare = wall_across_link(ChannelKind::kTdpa, 0.030, 6.0, {0.0, -1, 0.0, 0.0});
  const LoopResult kept = wall_across_link(ChannelKind::kTdpa, 0.030, 6.0);
  const ChannelSettings cs;
  EXPECT_GT(kept.handed_J, bare.handed_J);
  EXPECT_LT(kept.handed_J, bare.handed_J + 2.0 * cs.tdpa_reservoir_J);
  EXPECT_LT(kept.handed_J, 5e-3);
}

TEST(ChannelClosedLoop, TheWavesPriceIsADragInFreeMotion) {
  // reaching through free space at 5 mm/s, the direct channel and the TDPA
  // display nothing; the wave variables' impedance b is felt as a damper
  const double b = ChannelSettings{}.wave_impedance_N_s_m;
  EXPECT_LT(wall_across_link(ChannelKind::kDirect, 0.0).free_drag_N, 1e-9);
  EXPECT_LT(wall_across_link(ChannelKind::kTdpa, 0.0).free_drag_N, 1e-9);
  const double drag = wall_across_link(ChannelKind::kWave, 0.0).free_drag_N;
  EXPECT_GT(drag, 0.5 * b * 0.005);
  EXPECT_LT(drag, 3.0 * b * 0.005);
}

TEST(MasterEndpoint, TheForceIsZeroOnTheFirstTickPastTheDeadlineAndRampsBack) {
  const ChannelSettings cs = master_settings(ChannelKind::kDirect, 0.1);
  MasterEndpoint m(cs);
  const devices::DeviceSample s = valid_sample();
  SlavePacket p;
  p.force_N = Vec3(1, 0, 0);
  int seq = 0;
  auto tick = [&](int k, bool packet) {
    if (packet) {
      p.stamp.seq = ++seq;
      p.stamp.sent = tick_time(k);
      m.receive(p, tick_time(k));
    }
    const Wrench w = m.tick(s, 3, tick_time(k), kTick);
    m.rendered(w);
    return w.force_N.x();
  };
  for (int k = 0; k < 200; ++k) tick(k, true);
  EXPECT_NEAR(tick(200, true), 1.0, 1e-12);
  // silent from 201 on: the deadline (50 ms) passes after tick 250
  for (int k = 201; k <= 250; ++k) EXPECT_NEAR(tick(k, false), 1.0, 1e-12) << k;
  EXPECT_EQ(tick(251, false), 0.0);
  EXPECT_EQ(m.monitor().drops(), 1u);
  // back: in over the ramp's 100 ms
  EXPECT_NEAR(tick(300, true), 0.01, 1e-9);
  for (int k = 301; k < 350; ++k) tick(k, true);
  EXPECT_NEAR(tick(350, true), 0.51, 1e-9);
  for (int k = 351; k < 400; ++k) tick(k, true);
  EXPECT_NEAR(tick(400, true), 1.0, 1e-12);
}

TEST(SlaveEndpoint, HoldsItsPoseWhileTheMasterIsGone) {
  for (ChannelKind kind : {ChannelKind::kDirect, ChannelKind::kTdpa, ChannelKind::kWave}) {
    SCOPED_TRACE(to_string(kind));
    ChannelSettings cs;
    cs.kind = kind;
    SlaveEndpoint e(cs);
    EXPECT_FALSE(e.command(tick_time(0), kTick).valid);
    MasterPacket p;
    p.stamp.peer_session = e.session();  // the master's books are against this slave
    for (int k = 0; k < 100; ++k) {
      p.stamp.seq = k + 1;
      p.stamp.sent = tick_time(k);
      p.position_m = Vec3(0.0001 * k, 0, 0);
      p.velocity_m_s = Vec3(0.1, 0, 0);
      // the master's wave for its motion (what its end would send with no force)
      const double b = cs.wave_impedance_N_s_m;
      p.channel.wave = {std::sqrt(2 * b) * 0.1 / 2, 0, 0, 0, 0, 0};
      p.channel.period_s = kTick;
      p.channel.energy_in_J = 1.0;  // plenty to spend
      e.receive(p, tick_time(k));
      const devices::DeviceSample& c = e.command(tick_time(k), kTick);
      e.returned(Wrench{}, c.position_m, c.orientation, {}, 0, tick_time(k), kTick);
    }
    const Vec3 last = e.command(tick_time(100), kTick).position_m;
    EXPECT_GT(last.x(), 0.003);  // it followed
    for (int k = 151; k < 300; ++k) {
      const devices::DeviceSample& c = e.command(tick_time(k), kTick);
      ASSERT_TRUE(c.valid);
      EXPECT_EQ(c.position_m, e.command(tick_time(151), kTick).position_m);
      EXPECT_EQ(c.velocity_m_s, Vec3::Zero());
    }
  }
}

}  // namespace
}  // namespace falconry::engine
