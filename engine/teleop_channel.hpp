// The two-port channel between a master's haptic loop and a slave (seed 000's
// teleoperator split across a link): what each end sends every tick, what
// each end makes of what it receives, and the passivity layer that keeps the
// channel from generating energy under delay, jitter and loss.
//
// Everything is in the master's units: positions and velocities are the
// master device's (the slave's scene scales them into its own space, as it
// does on one machine), forces are what the master displays (the scene's
// wrench, its force gain applied). The master sends its pose and twist; the
// slave commands its scene with a pose made from them and returns the
// scene's wrench. Three channels:
//
//   direct  the pose goes through as it is and the wrench comes back as it is;
//           passive only without delay (seed 000's one-machine case)
//   tdpa    the time-domain passivity approach (Ryu, Artigas and Preusche
//           2010): each end splits the power at its port into energy that
//           entered the channel and energy that left it, and sends the energy
//           that entered; each end lets no more leave than the other end has
//           put in. At the master a damper on the hand's motion (the observer
//           and controller of Hannaford and Ryu, passivity_observer.hpp); at
//           the slave the pose command's step is shortened (the
//           position-based form, whose drift is taken back whenever energy
//           allows, Artigas et al. 2011)
//   wave    Niemeyer and Slotine's wave variables u = (b xdot + F)/sqrt(2b),
//           v = (b xdot - F)/sqrt(2b): passive for any constant delay, a
//           damper b at the master and a compliance 1/b at the slave. A
//           missing wave sample is made up from the one before, no more of it
//           than the samples that arrived carried (chosen over a zero wave,
//           which stutters at every loss)
//
// The link's figures (delay from the round trip, RFC 3550 jitter, samples
// lost, reordered, the age of the newest) are kept by a LinkMonitor on each
// end. A link whose newest sample is older than its deadline is down: the
// master displays no force (within a tick of the deadline) and ramps back in
// when samples return; the slave holds its pose. Plain data and arithmetic:
// no allocation, no locks, no I/O.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include <Eigen/Geometry>

#include "core/clock.hpp"
#include "core/eigen_types.hpp"
#include "devices/haptic_device.hpp"
#include "engine/passivity_observer.hpp"
#include "engine/snapshot.hpp"

namespace falconry::engine {

enum class ChannelKind : std::uint8_t { kDirect = 0, kTdpa = 1, kWave = 2 };
inline constexpr std::array<std::string_view, 3> kChannelNames{"direct", "tdpa", "wave"};
const char* to_string(ChannelKind kind);
// "direct", "tdpa" or "wave"; false for anything else
bool parse_channel(std::string_view name, ChannelKind& kind);

struct ChannelSettings {
  ChannelKind kind = ChannelKind::kTdpa;
  // the wave impedance b: the damper the master feels in free motion and the
  // slave's compliance 1/b. Chosen: 12 N s/m, about the firm hand's own
  // damping (8 N s/m on each grip), so free motion drags no more than the
  // hand already does; and 0.06 N m s/rad in rotation (the stylus' torque
  // range over its turning speeds, 0.25 N m at 4 rad/s)
  double wave_impedance_N_s_m = 12.0;
  double wave_impedance_Nm_s_rad = 0.06;
  // the impedances --wave-impedance may set (N s/m)
  static constexpr double kMinWaveImpedance_N_s_m = 0.5, kMaxWaveImpedance_N_s_m = 200.0;
  static bool wave_impedance_in_range(double b) {
    return b >= kMinWaveImpedance_N_s_m && b <= kMaxWaveImpedance_N_s_m;
  }
  // the link is down when its newest sample is older than this. Chosen: 50 ms,
  // 50 samples at 1 kHz: the longest loss burst a loaded machine's loop stalls
  // make, and a tenth of the time a hand takes to notice a force has gone
  Nanos deadline{std::chrono::milliseconds(50)};
  // the master's force ramps back over this when the link returns (as the
  // guard's ramp at the start, [safety] ramp_s's default)
  double ramp_s = 0.5;
  // tdpa: the energy each port's controller may hand out beyond what the
  // other end has put in so far, translation and rotation [J]: the channel
  // starts a session holding it, so it stays passive (it gives no more than
  // it took plus what it started with, twice the two at most, both ports,
  // as long as the master's capped damper can take out what it must: under
  // loop stalls it cannot always, docs/network.md). Without it, every step of the hand against a force draws on
  // energy whose match from the other end is still on its way (a round
  // trip), and the controller takes the force away until it arrives: a
  // rattle of pulses as large as the force, at every encoder count. Chosen:
  // 0.4 mJ and 0.1 mJ, so the most a session's channel hands out that way
  // (1 mJ) is what a hand absorbs from a stable contact's impact
  // (kGeneratingSome_J); a 1.5 N force over a 1 ms round trip draws 75 uJ
  // at 5 cm/s
  double tdpa_reservoir_J = 0.4e-3;
  double tdpa_reservoir_rotation_J = 0.1e-3;
};

// what each end puts in every packet for the other's link figures
struct PacketStamp {
  // the sender's run, drawn at random when it starts: a restarted end is a
  // new session, whose sequence starts again from 1
  std::uint64_t session = 0;
  // the other end's session this sender's books are against (0: none yet):
  // its energy packet counts only for the session it names
  std::uint64_t peer_session = 0;
  std::uint64_t seq = 0;  // 1, 2, ... a tick
  Nanos sent{0};          // the sender's clock
  // the newest packet the sender had from the other end: its stamp, and how
  // long the sender held it before this packet went (the round trip less that)
  std::uint64_t echo_seq = 0;
  Nanos echo_sent{0};
  Nanos echo_held{0};
};

// the passivity layer's share of a packet: the energy packets of the TDPA,
// the wave of the wave variables
struct ChannelData {
  // the energy that has entered the channel at the sender's port since the
  // start, translation and rotation [J] (tdpa)
  double energy_in_J = 0.0;
  double energy_in_rotation_J = 0.0;
  // the wave the sender puts on the channel: u from the master, v from the
  // slave; translation then rotation [sqrt(W)] (wave)
  std::array<double, 6> wave{};
  double period_s = 0.0;  // the sender's tick: the time one wave sample stands for
};

struct MasterPacket {
  PacketStamp stamp;
  Vec3 position_m = Vec3::Zero();  // the master's tool, its device frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Vec3 velocity_m_s = Vec3::Zero();
  Vec3 angular_velocity_rad_s = Vec3::Zero();  // device frame
  std::uint8_t buttons = 0;
  std::int32_t degrees_of_freedom = 3;
  ChannelData channel;
};

struct SlavePacket {
  PacketStamp stamp;
  Vec3 force_N = Vec3::Zero();  // what the master is to display
  Vec3 torque_Nm = Vec3::Zero();
  // the slave's tool in its own frame (the needle's tip), for the master's view and ROS
  Vec3 tool_position_m = Vec3::Zero();
  Eigen::Quaterniond tool_orientation = Eigen::Quaterniond::Identity();
  std::array<double, 6> joints_rad{};  // the slave arm's joints, when it has them
  std::uint32_t faults = 0;           // the slave scene's kFault* bits
  ChannelData channel;
};

// The slave's coupling, for those who watch it (falconry_msgs/CouplingState):
// seed 000's Fig. 7 as the slave runs it.
struct CouplingInfo {
  std::uint8_t scheme = 0;  // 0 uncoupled, 1 coupled
  double share = 0.0;
  Vec3 master_target_m = Vec3::Zero(), reference_m = Vec3::Zero(), tool_m = Vec3::Zero();
  Eigen::Quaterniond master_target_q = Eigen::Quaterniond::Identity(), reference_q = Eigen::Quaterniond::Identity(),
                     tool_q = Eigen::Quaterniond::Identity();
  Vec3 sensor_force_N = Vec3::Zero(), sensor_torque_Nm = Vec3::Zero();
  double depth_m = 0.0;
};

// a session id for an end starting now (random, never 0)
std::uint64_t new_session_id();

// One end's view of the link: what arrives, judged against what was sent.
// It follows one session of the other end: a packet of another session is
// a second end on the same topics while this one is up (counted as foreign,
// and dropped), or the other end restarted once this one has gone past its
// deadline (a new session: its counts start again).
class LinkMonitor {
 public:
  explicit LinkMonitor(Nanos deadline = ChannelSettings{}.deadline) : deadline_(deadline) {}
  enum class Arrival {
    kUse,         // the newest of the session: use it
    kNewSession,  // the first of a new session of the other end: start its books again, then use it
    kLate,        // an older one overtook it, or it is older than the deadline: counted as reordered, dropped
    kForeign,     // from another end than the one followed: counted, dropped
  };
  // a packet arrived at `now`
  Arrival arrive(const PacketStamp& stamp, Nanos now);
  // the other end's session followed (0 before the first packet)
  std::uint64_t peer_session() const { return peer_session_; }
  // sessions of the other end seen (a restart makes another), packets from a second end
  std::uint64_t sessions() const { return sessions_; }
  std::uint64_t foreign() const { return foreign_; }
  // the round trip of a packet of ours the other end echoed, arriving `now`
  void echo(const PacketStamp& stamp, Nanos now);

  bool ever() const { return received_ > 0; }
  // no sample yet, or the newest is older than the deadline
  bool down(Nanos now) const { return !ever() || now - last_arrival_ > deadline_; }
  Nanos age(Nanos now) const { return ever() ? now - last_arrival_ : Nanos::max(); }
  Nanos deadline() const { return deadline_; }
  std::uint64_t received() const { return received_; }
  // the sequence numbers skipped: sent and never arrived (or overwritten in a keep-last-1 cache)
  std::uint64_t lost() const;
  std::uint64_t reordered() const { return reordered_; }
  // the times the link went down after it had been up, and came up again
  std::uint64_t drops() const { return drops_; }
  // RFC 3550's interarrival jitter [s]: the mean deviation of the transit time
  double jitter_s() const { return jitter_s_; }
  // half the newest round trip [s] (a delay each way, as a clock-free estimate), -1 before the first echo
  double delay_s() const { return delay_s_; }
  double round_trip_s() const { return round_trip_s_; }
  const PacketStamp& newest() const { return newest_; }
  Nanos newest_arrival() const { return last_arrival_; }
  // counts a drop once when the link is found down (call each tick)
  void watch(Nanos now);
  // the next packet's stamp of this end, sent at `now`: its sequence, the
  // session its books are against, and the echo of the newest packet taken
  void stamp(PacketStamp& out, Nanos now) const;

 private:
  Nanos deadline_;
  PacketStamp newest_{};
  Nanos last_arrival_{0};
  double last_transit_s_ = 0.0;
  // the session's fastest transit (the two clocks' offset and the link's
  // least delay), let up 100 us a second so clocks that drift apart do not
  // age every sample; a sample whose transit exceeds it by the deadline is
  // older than the deadline however it was held (a stalled process's queue)
  double fastest_transit_s_ = 0.0;
  Nanos fastest_at_{0};
  std::uint64_t first_seq_ = 0, received_ = 0, reordered_ = 0, drops_ = 0;
  std::uint64_t peer_session_ = 0, sessions_ = 0, foreign_ = 0;
  bool following_ = false;
  std::uint64_t lost_before_ = 0;  // the sessions before this one's
  std::uint64_t session_received_ = 0;
  double jitter_s_ = 0.0;
  double delay_s_ = -1.0, round_trip_s_ = -1.0;
  bool was_down_ = false;
};

// The energy each end of the channel keeps, per channel (translation, rotation).
struct ChannelEnergy {
  EnergyFlow translation, rotation;
  // what the other end says has entered at its port
  double remote_in_J = 0.0, remote_in_rotation_J = 0.0;
};

// A wave's receiver: the newest wave, held through a missing sample, never
// putting out more energy than the samples that arrived brought.
class WaveReceiver {
 public:
  // a wave sample arrived (a sample stands for one of the sender's periods)
  void arrive(const std::array<double, 6>& wave, double period_s);
  // the wave for this tick
  std::array<double, 6> take(double period_s);
  double received_J() const { return received_J_; }
  double used_J() const { return used_J_; }

 private:
  std::array<double, 6> last_{};
  double received_J_ = 0.0, used_J_ = 0.0;
};

// The master's end: the device's sample in, the wrench to display and the
// packet to send out.
class MasterEndpoint {
 public:
  explicit MasterEndpoint(const ChannelSettings& settings = {});
  const ChannelSettings& settings() const { return settings_; }

  // a packet from the slave, at `now` (older than the newest: counted, dropped)
  void receive(const SlavePacket& packet, Nanos now);
  // this tick: the wrench to display for the device's sample
  Wrench tick(const devices::DeviceSample& sample, int degrees_of_freedom, Nanos now, double period_s);
  // what the device rendered of it (HapticTask::rendered): the energy is
  // counted against it, and the packet to send is made; outgoing() then holds it
  void rendered(const Wrench& wrench);
  const MasterPacket& outgoing() const { return out_; }

  const LinkMonitor& monitor() const { return monitor_; }
  bool link_down(Nanos now) const { return monitor_.down(now); }
  double share() const { return share_; }  // the force's ramp after the link returns, 0..1
  const ChannelEnergy& energy() const { return energy_; }
  // the TDPA's damper this tick (0 when it was not needed)
  double damping_N_s_m() const { return damping_N_s_m_; }
  double damping_Nm_s_rad() const { return damping_Nm_s_rad_; }
  // the force the damper took away this tick (alpha |v|: the damping alone
  // says little near a still hand, where alpha is large and its force small)
  double held_back_N() const { return held_back_N_; }
  // the slave's wrench as it arrived, before the channel (what a transparent link would display)
  const Wrench& received_wrench() const { return received_; }
  const SlavePacket& newest() const { return newest_; }
  std::uint64_t session() const { return out_.stamp.session; }
  // packets from a slave that follows another master (this one is a second
  // master on its topics): not used, so nothing of them is felt
  std::uint64_t not_followed() const { return not_followed_; }

 private:
  // a new session of the slave: this end's books start again with it
  void restart_books();
  ChannelSettings settings_;
  LinkMonitor monitor_;
  MasterPacket out_;
  SlavePacket newest_;
  std::uint64_t not_followed_ = 0;
  Wrench received_, displayed_;  // the last rendered: counted at the next tick
  double period_s_ = 0.0;
  WaveReceiver wave_;
  ChannelEnergy energy_;
  Vec3 last_position_m_ = Vec3::Zero();
  Eigen::Quaterniond last_orientation_ = Eigen::Quaterniond::Identity();
  Vec3 velocity_ = Vec3::Zero(), angular_velocity_ = Vec3::Zero();
  bool has_pose_ = false;
  double share_ = 0.0;
  double damping_N_s_m_ = 0.0, damping_Nm_s_rad_ = 0.0, held_back_N_ = 0.0;
};

// The slave's end: the master's packets in, the sample that commands the
// slave's scene, and the scene's wrench back out.
class SlaveEndpoint {
 public:
  explicit SlaveEndpoint(const ChannelSettings& settings = {});
  const ChannelSettings& settings() const { return settings_; }

  void receive(const MasterPacket& packet, Nanos now);
  // the sample the slave's scene gets this tick: the master's pose through
  // the channel; held where it is while the link is down. Not valid before
  // the first packet.
  const devices::DeviceSample& command(Nanos now, double period_s);
  int degrees_of_freedom() const { return newest_.degrees_of_freedom; }
  // the scene's wrench for that command (master units), and what else the
  // packet carries; outgoing() then holds it
  void returned(const Wrench& wrench, const Vec3& tool_position_m, const Eigen::Quaterniond& tool_orientation,
                const std::array<double, 6>& joints_rad, std::uint32_t faults, Nanos now, double period_s);
  const SlavePacket& outgoing() const { return out_; }

  const LinkMonitor& monitor() const { return monitor_; }
  const ChannelEnergy& energy() const { return energy_; }
  // how far the command trails the master's pose as it arrived (the TDPA's
  // and the wave's drift) [m, rad]
  double drift_m() const { return (newest_.position_m - sample_.position_m).norm(); }
  const MasterPacket& newest() const { return newest_; }
  std::uint64_t session() const { return out_.stamp.session; }

 private:
  ChannelSettings settings_;
  LinkMonitor monitor_;
  MasterPacket newest_;
  SlavePacket out_;
  devices::DeviceSample sample_;
  Wrench returned_;  // the scene's last wrench: what the slave side pushes on the channel
  WaveReceiver wave_;
  ChannelEnergy energy_;
  bool started_ = false;
};

// the snapshot's figures of either end at `now`
LinkFigures link_figures(const MasterEndpoint& master, Nanos now);
LinkFigures link_figures(const SlaveEndpoint& slave, Nanos now);

}  // namespace falconry::engine
