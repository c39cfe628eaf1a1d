// One end of a teleoperation link over Eclipse Cyclone DDS, in ROS 2's wire
// layout (engine/net/idl): the master's pose, twist and channel state out
// and the slave's wrench and channel state in, or the other way round, plus
// the slave's pose, joints and coupling for anyone watching, each end's
// session state and the master's parameter sets. The only code that touches
// DDS; nothing of it shows in this header. docs/network.md has the topics,
// their types and their QoS.
//
// Topics, under rt/<namespace>/ (ROS 2's prefix for its topics):
//   master/pose     geometry_msgs/PoseStamped   1 kHz  best effort, keep last 1, deadline
//   master/twist    geometry_msgs/TwistStamped  1 kHz  "
//   master/channel  falconry_msgs/ChannelState  1 kHz  "
//   slave/wrench    geometry_msgs/WrenchStamped 1 kHz  "
//   slave/channel   falconry_msgs/ChannelState  1 kHz  "
//   slave/pose      geometry_msgs/PoseStamped   100 Hz best effort, keep last 1
//   slave/joint_states sensor_msgs/JointState   100 Hz "
//   slave/coupling  falconry_msgs/CouplingState 100 Hz "
//   slave/view      falconry_msgs/SceneView     50 Hz  " (the slave scene's view, for the master's window)
//   session         falconry_msgs/SessionState  on change, reliable, transient local, keep last 1 per end
//   params          falconry_msgs/ParamSet      on change, reliable, transient local, keep last 1
// The haptic thread makes no DDS call: send() hands the packet to a writer
// thread through a lock-free ring, and take() pops what Cyclone's delivery
// thread (a listener) has queued into another, so a tick never waits on
// Cyclone's locks nor allocates (bench/net_bench measures what a tick
// costs, and the round trip, which pays for the two hand-offs).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/clock.hpp"
#include "engine/teleop_channel.hpp"

namespace falconry::engine::net {

// the protocol of these topics (SessionState.protocol): both ends must agree
inline constexpr std::uint32_t kProtocol = 2;
// every Nth tick publishes the slave's pose, joints and coupling (1 kHz / 10: 100 Hz)
inline constexpr int kObserveEvery = 10;
// and its scene's view (50 Hz: more than a window's frames need)
inline constexpr int kViewEvery = 20;
// the frames the poses are in (their header's frame_id)
inline constexpr const char* kMasterFrame = "falconry_master";  // the master device's frame
inline constexpr const char* kSlaveFrame = "falconry_slave";    // the slave scene's world

struct DdsOptions {
  int domain = 0;                      // the DDS domain id (ROS_DOMAIN_ID), 0..232
  std::string topic_namespace = "falconry";
  // Cyclone on the loopback interface alone, multicast off, discovery by
  // unicast to 127.0.0.1: both ends on this machine (tests, CI)
  bool loopback = false;
  // peers to discover by unicast (a network without multicast), host names or addresses
  std::vector<std::string> peers{};
  // a Cyclone configuration file (CYCLONEDDS_URI's, for one run); empty: Cyclone's own defaults and CYCLONEDDS_URI
  std::string config_file{};
  Nanos deadline = ChannelSettings{}.deadline;  // the state streams' deadline QoS
  // the haptic loop's period, when its ticks send: the writer thread then
  // waits for each tick's packet on a timer and a short spin, and the tick
  // wakes it (a system call) only when a packet comes off that beat.
  // Zero: every packet wakes the writer.
  Nanos tick_period{0};
};

// the topics' names for a namespace: rt/<namespace>/master/pose ...
struct TopicNames {
  std::string master_pose, master_twist, master_channel;
  std::string slave_wrench, slave_channel, slave_pose, slave_joints, slave_coupling, slave_view;
  std::string session, params;
};
TopicNames topic_names(const std::string& topic_namespace);
// a namespace is a ROS 2 name: letters, digits and '_', '/' between parts,
// at most kMaxNamespace characters; empty when sound
inline constexpr std::size_t kMaxNamespace = 200;
std::string check_namespace(const std::string& topic_namespace);

// each end's part in a session
struct SessionInfo {
  std::string role;   // "master" | "slave"
  std::string state;  // "running" | "leaving"
  std::string scene;
  ChannelKind channel = ChannelKind::kTdpa;
  double rate_hz = 0.0;
  double wave_impedance_N_s_m = 0.0, wave_impedance_Nm_s_rad = 0.0;
  double deadline_s = 0.0;
  std::uint32_t protocol = kProtocol;
};
// why two ends cannot work together (a different channel, protocol, wave
// impedance or rate); empty when they can
std::string mismatch(const SessionInfo& mine, const SessionInfo& theirs);

// what the DDS layer itself has seen
struct DdsStatus {
  std::uint32_t deadline_missed = 0;  // the state readers' requested deadline, missed
  std::uint64_t queue_dropped = 0;    // packets a full ring (a stalled thread) left out, either way
  std::uint32_t peers_alive = 0;      // the other end's state writers DDS holds alive
  std::uint32_t matched = 0;          // the other end's state readers our writers reach
};

class DdsEndpoint {
 public:
  enum class Role { kMaster, kSlave };
  // null and `error` when DDS cannot start (a bad domain, configuration or peer)
  static std::unique_ptr<DdsEndpoint> open(Role role, const DdsOptions& options, std::string& error);
  ~DdsEndpoint();
  DdsEndpoint(const DdsEndpoint&) = delete;
  DdsEndpoint& operator=(const DdsEndpoint&) = delete;
  Role role() const { return role_; }

  // --- the haptic thread ---
  // the master's packet, its pose and twist (master)
  void send(const MasterPacket& packet);
  // the slave's packet; every kObserveEvery-th call also the slave's pose, joints and coupling (slave)
  void send(const SlavePacket& packet, const CouplingInfo* coupling);
  // the slave scene's view (slave), and the newest that came (master; false when none is new)
  void send_view(const std::string& scene, const std::byte* view, std::size_t bytes);
  bool take_view(std::byte* view, std::size_t bytes);
  // the newest packet from the other end since the last take; false when none
  bool take(SlavePacket& packet);
  bool take(MasterPacket& packet);
  // waits up to `timeout` for a packet to come (not on a haptic thread: for
  // benchmarks and tools); true when one is there to take
  bool wait(Nanos timeout);
  DdsStatus status();

  // --- any one thread ---
  void announce(const SessionInfo& mine);
  // the other end's newest session state; false before one came
  bool peer(SessionInfo& theirs);
  // the master's parameter sets: their keys, once, before the loop runs
  // (any thread), then each set from the haptic thread, handed to the writer
  // thread as the packets are (no DDS call, no allocation); at most
  // kSnapshotParams values, in the keys' order
  void set_param_keys(const std::vector<std::string>& keys);
  // `session`: the sending master's (its packets' PacketStamp::session)
  void send_params(const std::array<double, kSnapshotParams>& values, std::uint64_t session);
  // the newest set that came from the master of session `from` (slave, not
  // on the haptic thread); false when none is new. Sets from any other
  // master are taken, not applied, and counted in `refused`.
  bool take_params(std::uint64_t from, std::vector<std::string>& keys, std::vector<double>& values,
                   std::uint64_t& refused);

  struct Impl;  // (its callbacks are Cyclone's)

 private:
  DdsEndpoint(Role role, std::unique_ptr<Impl> impl);
  Role role_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace falconry::engine::net
