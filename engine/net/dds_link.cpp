#include "engine/net/dds_link.hpp"

#include <dds/dds.h>
#include <netdb.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <optional>
#include <semaphore>
#include <sstream>
#include <thread>

#include "core/exchange.hpp"
#include "core/text.hpp"

#include <falconry_messages.h>
#include <ros_messages.h>

namespace falconry::engine::net {

namespace {

using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using TwistStamped = geometry_msgs_msg_dds__TwistStamped_;
using WrenchStamped = geometry_msgs_msg_dds__WrenchStamped_;
using JointState = sensor_msgs_msg_dds__JointState_;
using ChannelState = falconry_msgs_msg_dds__ChannelState_;
using CouplingState = falconry_msgs_msg_dds__CouplingState_;
using SessionState = falconry_msgs_msg_dds__SessionState_;
using ParamSet = falconry_msgs_msg_dds__ParamSet_;
using SceneView = falconry_msgs_msg_dds__SceneView_;

// ROS 2's time: the wall clock, as builtin_interfaces/Time
builtin_interfaces_msg_dds__Time_ wall_stamp() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return builtin_interfaces_msg_dds__Time_{static_cast<std::int32_t>(ts.tv_sec), static_cast<std::uint32_t>(ts.tv_nsec)};
}

// the frame ids are written, never freed by us or by Cyclone (a writer only reads them)
char* frame(const char* name) { return const_cast<char*>(name); }

void put(geometry_msgs_msg_dds__Point_& p, const Vec3& v) { p = {v.x(), v.y(), v.z()}; }
void put(geometry_msgs_msg_dds__Vector3_& p, const Vec3& v) { p = {v.x(), v.y(), v.z()}; }
void put(geometry_msgs_msg_dds__Quaternion_& p, const Eigen::Quaterniond& q) { p = {q.x(), q.y(), q.z(), q.w()}; }
void put(geometry_msgs_msg_dds__Pose_& p, const Vec3& v, const Eigen::Quaterniond& q) {
  put(p.position, v);
  put(p.orientation, q);
}
Vec3 get(const geometry_msgs_msg_dds__Point_& p) { return Vec3(p.x, p.y, p.z); }
Vec3 get(const geometry_msgs_msg_dds__Vector3_& p) { return Vec3(p.x, p.y, p.z); }
Eigen::Quaterniond get(const geometry_msgs_msg_dds__Quaternion_& q) {
  Eigen::Quaterniond r(q.w, q.x, q.y, q.z);
  // a zero or non-finite quaternion from the wire is no orientation: identity
  const double n = r.norm();
  return std::isfinite(n) && n > 1e-9 ? r.normalized() : Eigen::Quaterniond::Identity();
}

void put_stamp(ChannelState& c, const PacketStamp& s) {
  c.session = s.session;
  c.peer_session = s.peer_session;
  c.seq = s.seq;
  c.sent_ns = s.sent.count();
  c.echo_seq = s.echo_seq;
  c.echo_sent_ns = s.echo_sent.count();
  c.echo_held_ns = s.echo_held.count();
}
PacketStamp get_stamp(const ChannelState& c) {
  PacketStamp s;
  s.session = c.session;
  s.peer_session = c.peer_session;
  s.seq = c.seq;
  s.sent = Nanos{c.sent_ns};
  s.echo_seq = c.echo_seq;
  s.echo_sent = Nanos{c.echo_sent_ns};
  s.echo_held = Nanos{c.echo_held_ns};
  return s;
}
void put_channel(ChannelState& c, const ChannelData& d) {
  c.energy_in_j = d.energy_in_J;
  c.energy_in_rotation_j = d.energy_in_rotation_J;
  for (std::size_t i = 0; i < 6; ++i) c.wave[i] = d.wave[i];
  c.period_s = d.period_s;
}
// a wire's numbers, kept finite: a NaN from the other end would be a NaN in the hand
double finite(double v) { return std::isfinite(v) ? v : 0.0; }
ChannelData get_channel(const ChannelState& c) {
  ChannelData d;
  d.energy_in_J = finite(c.energy_in_j);
  d.energy_in_rotation_J = finite(c.energy_in_rotation_j);
  for (std::size_t i = 0; i < 6; ++i) d.wave[i] = finite(c.wave[i]);
  d.period_s = std::isfinite(c.period_s) && c.period_s > 0.0 && c.period_s < 0.1 ? c.period_s : 0.0;
  return d;
}
Vec3 finite(const Vec3& v) { return v.allFinite() ? v : Vec3::Zero(); }

// A reliable writer (parameters, session control) deleted with data its
// reader has not acknowledged waits for the acknowledgement up to its linger,
// Cyclone's default 1 s; a peer killed outright never sends it, so an end
// whose other end was killed with SIGKILL took 1.2 to 2.8 s to exit. Chosen:
// 200 ms, a hundred round trips of a LAN, for what is sent last to a live
// peer (the "leaving" announcement). Measured: 1153 ms to exit before, 275
// to 354 ms with 200 ms.
constexpr const char* kWriterLinger = "200ms";

// what Falconry sets before anything a user gives (CYCLONEDDS_URI, --dds-config), which may set it otherwise
std::string defaults_xml() {
  return std::string("<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Internal><WriterLingerDuration>") +
         kWriterLinger + "</WriterLingerDuration></Internal></Domain></CycloneDDS>";
}

std::string config_xml(const DdsOptions& o) {
  std::string xml = "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General>";
  if (o.loopback) xml += "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>false</AllowMulticast>";
  xml += "</General><Discovery>";
  if (o.loopback || !o.peers.empty()) {
    // unicast discovery: a participant index for each process, and the peers to ask
    xml += "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers>";
    if (o.loopback) xml += "<Peer address=\"127.0.0.1\"/>";
    for (const std::string& p : o.peers) xml += "<Peer address=\"" + p + "\"/>";
    xml += "</Peers>";
  }
  xml += "</Discovery></Domain></CycloneDDS>";
  return xml;
}

}  // namespace

TopicNames topic_names(const std::string& ns) {
  const std::string r = "rt/" + ns + "/";
  return TopicNames{r + "master/pose",   r + "master/twist",      r + "master/channel", r + "slave/wrench",
                    r + "slave/channel", r + "slave/pose",        r + "slave/joint_states", r + "slave/coupling",
                    r + "slave/view",    r + "session",           r + "params"};
}

std::string check_namespace(const std::string& ns) {
  if (ns.empty()) return "the topic namespace is empty; give one such as 'falconry' or 'lab/falconry'";
  if (ns.size() > kMaxNamespace)
    return "the topic namespace is " + std::to_string(ns.size()) + " characters long; give at most " +
           std::to_string(kMaxNamespace);
  if (ns.front() == '/') return "the topic namespace starts with '/'; give it without (rt/ and the '/' are added)";
  bool start = true;
  for (char c : ns) {
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (c == '/') {
      if (start) return "the topic namespace '" + ns + "' has an empty part; ROS 2 names are parts joined by single '/'";
      start = true;
      continue;
    }
    if (!letter && !digit)
      return "the topic namespace '" + printable(ns) + "' holds '" + printable(std::string(1, c)) +
             "'; ROS 2 names take letters, digits, '_' and '/'";
    if (start && digit) return "a part of the topic namespace '" + ns + "' starts with a digit; ROS 2 names may not";
    start = false;
  }
  if (start) return "the topic namespace '" + ns + "' ends in '/': drop the last '/'";
  return {};
}

std::string mismatch(const SessionInfo& a, const SessionInfo& b) {
  if (a.protocol != b.protocol)
    return "the other end speaks protocol " + std::to_string(b.protocol) + ", this one " + std::to_string(a.protocol) +
           ": run the same Falconry on both machines";
  if (a.channel != b.channel)
    return std::string("the other end runs the ") + to_string(b.channel) + " channel, this one " +
           to_string(a.channel) + ": give both the same --channel";
  if (a.channel == ChannelKind::kWave &&
      (a.wave_impedance_N_s_m != b.wave_impedance_N_s_m || a.wave_impedance_Nm_s_rad != b.wave_impedance_Nm_s_rad))
    return "the two ends' wave impedances differ: give both the same --wave-impedance";
  if (a.rate_hz != b.rate_hz) {
    // as few digits as tell the two apart (1000.0000001 is not 1000)
    char other[40], here[40];
    for (int digits = 6; digits <= 17; ++digits) {
      std::snprintf(other, sizeof other, "%.*g", digits, b.rate_hz);
      std::snprintf(here, sizeof here, "%.*g", digits, a.rate_hz);
      if (std::strcmp(other, here) != 0) break;
    }
    return std::string("the other end runs at ") + other + " Hz, this one at " + here + " Hz: give both the same --rate";
  }
  if (!a.scene.empty() && !b.scene.empty() && a.scene != b.scene)
    return "the other end runs the " + b.scene + " scene, this one " + a.scene + ": give both the same --scene";
  return {};
}

// what the haptic thread hands the writer thread
struct Outgoing {
  std::chrono::steady_clock::time_point queued{};  // when the tick queued it: the writer's beat
  bool master = true;
  MasterPacket m{};
  SlavePacket s{};
  bool has_coupling = false;
  CouplingInfo coupling{};
};

struct ViewSlot {
  std::array<std::byte, kSceneViewBytes> bytes{};
  std::size_t size = 0;
};

// the writer's wait for a tick's packet: from this long before it is due, on
// a timer (which on a VM may wake it tens of microseconds late), to this long
// after, spinning; then it sleeps until woken
constexpr Nanos kWriterEarly{std::chrono::microseconds(30)};
constexpr Nanos kWriterLate{std::chrono::microseconds(50)};

// one turn of the spin: the CPU goes to any other thread that is ready (the
// listener, the other end's threads on a machine with few cores)
inline void spin_pause() { sched_yield(); }

struct DdsEndpoint::Impl {
  DdsOptions options;
  TopicNames names;
  DdsEndpoint::Role role = DdsEndpoint::Role::kMaster;
  dds_entity_t domain = 0;  // the domain this end made with its configuration (or 0)
  dds_entity_t participant = 0;
  // ours and theirs
  dds_entity_t w_pose = 0, w_twist = 0, w_channel = 0, w_wrench = 0, w_slave_pose = 0, w_joints = 0, w_coupling = 0;
  dds_entity_t r_channel = 0;
  dds_entity_t w_session = 0, r_session = 0, w_params = 0, r_params = 0, w_view = 0, r_view = 0;
  int observe_tick = 0, view_tick = 0;
  std::uint64_t params_seq = 0;

  // The haptic thread makes no DDS call: it hands its packets to the
  // writer thread through a lock-free ring (never waiting on Cyclone's
  // locks), and pops what the listener (Cyclone's delivery thread) has
  // queued into another.
  SpscRing<Outgoing, 64> outgoing;
  std::counting_semaphore<> wake{0};
  // The writer sleeps on `wake` (and wants waking) only between beats; on
  // the beat it waits by a timer and a spin, and a tick makes no system
  // call. One word holds both sides: bit 0 the writer asleep, the rest the
  // hand-offs counted. Each side reads, modifies and writes it, so either the
  // writer finds a hand-off it has not seen, or the hand-off finds it asleep.
  std::atomic<std::uint64_t> handoffs{0};
  std::uint64_t handoffs_seen = 0;  // the writer's
  void wake_writer() {
    if (handoffs.fetch_add(2, std::memory_order_seq_cst) & 1u) wake.release();
  }
  bool writer_has_work() const {
    return outgoing.size() > 0 || view_pending.load(std::memory_order_acquire) ||
           params_pending.load(std::memory_order_acquire) || stopping.load(std::memory_order_acquire);
  }
  std::atomic<bool> stopping{false};
  std::thread writer;
  std::counting_semaphore<> arrived{0};  // a packet was queued (for wait())
  SpscRing<MasterPacket, 64> from_master;
  SpscRing<SlavePacket, 64> from_slave;
  TripleBuffer<ViewSlot> views;
  std::atomic<std::uint64_t> views_in{0};
  std::uint64_t views_taken = 0;
  std::string view_scene;
  ViewSlot view_out{};
  std::atomic<bool> view_pending{false};

  // the listener's sample (Cyclone reuses its frame_id's buffer)
  ChannelState channel{};

  ~Impl() {
    if (writer.joinable()) {
      stopping.store(true, std::memory_order_release);
      wake.release();
      writer.join();
    }
    // the listeners stop with the participant
    if (participant > 0) dds_delete(participant);
    if (domain > 0) dds_delete(domain);
    // the strings Cyclone allocated into the kept samples
    dds_sample_free(&channel, &falconry_msgs_msg_dds__ChannelState__desc, DDS_FREE_CONTENTS);
  }

  dds_entity_t topic(const dds_topic_descriptor_t* desc, const std::string& name, std::string& error) {
    const dds_entity_t t = dds_create_topic(participant, desc, name.c_str(), nullptr, nullptr);
    if (t < 0) error = "cannot create the DDS topic " + name + ": " + dds_strretcode(t);
    return t;
  }

  // the writer thread's: the control path's sample first, then the ROS 2
  // copies and (the slave's) the observations
  void write_channel(const MasterPacket& p);
  void write_channel(const SlavePacket& p);
  ChannelState out_channel{};
  Outgoing spare{};               // the haptic thread's, copied into the ring
  std::uint64_t ros_dropped = 0;  // packets a full ring (a stalled writer) left out
  void write_master(const MasterPacket& p);
  void write_slave(const SlavePacket& p, const CouplingInfo* coupling);
  void write_view();
  void write_params();
  // the master's parameter sets: keys set before the loop, values from the haptic thread
  std::vector<std::string> param_keys;
  std::vector<char*> param_key_ptrs;
  struct ParamsOut {
    std::array<double, kSnapshotParams> values{};
    std::uint64_t session = 0;
  };
  TripleBuffer<ParamsOut> params_out{};
  std::atomic<bool> params_pending{false};
  void run_writer() {
    // its timer wakes it when asked, not up to 50 us later (the default slack)
    prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    const Nanos period = options.tick_period;
    using Time = std::chrono::steady_clock::time_point;
    Time due{};        // when the next tick's packet should be queued (none yet: no beat)
    int late_run = 0;  // packets in a row queued past their beat's window
    while (true) {
      bool beat = false;
      if (period > Nanos::zero() && due != Time{}) {
        // from kWriterEarly before the packet is due, on a timer, then a spin to kWriterLate after
        std::this_thread::sleep_until(due - kWriterEarly);
        while (!writer_has_work() && std::chrono::steady_clock::now() < due + kWriterLate) spin_pause();
        beat = writer_has_work();
      }
      if (!beat) {
        // asleep, unless a hand-off came since the last look
        const std::uint64_t count = handoffs.fetch_or(1u, std::memory_order_seq_cst) >> 1;
        if (count == handoffs_seen && !writer_has_work()) wake.acquire();
        handoffs_seen = handoffs.fetch_and(~std::uint64_t{1}, std::memory_order_seq_cst) >> 1;
      }
      if (stopping.load(std::memory_order_acquire)) return;
      Time queued{};
      while (const std::optional<Outgoing> o = outgoing.pop()) {
        queued = o->queued;
        if (o->master) write_master(o->m);
        else write_slave(o->s, o->has_coupling ? &o->coupling : nullptr);
      }
      if (period > Nanos::zero() && queued != Time{}) {
        // The beat is the ticks' own (when each packet was queued, not when
        // it was found, whose lateness would add up). A packet on time or
        // early sets it; one late packet does not move it (the next, on
        // time, would wait for the beat it set); three in a row do.
        if (due == Time{} || queued <= due + kWriterLate || ++late_run >= 3) {
          due = queued + period;
          late_run = 0;
        } else {
          due += period;
        }
      }
      if (view_pending.exchange(false, std::memory_order_acq_rel)) write_view();
      if (params_pending.exchange(false, std::memory_order_acq_rel)) write_params();
    }
  }
  // Cyclone's delivery thread: the other end's channel state came
  void deliver();
  void deliver_view();
};

namespace {

dds_qos_t* state_qos(Nanos deadline) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(q, deadline.count());
  // the other end is declared gone a second after its process stops asserting it
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
  return q;
}
// what a state writer offers: a sample at least every 5 ms (it writes one a
// tick, 2 ms at the slowest rate); a reader asks for its link's deadline,
// which may be no shorter (so any two ends' deadlines match)
constexpr Nanos kOfferedDeadline{std::chrono::milliseconds(5)};

// a state reader keeps the last 8 of its writer's keep-last-1 stream, so two
// samples that come between two deliveries are both seen (and counted)
dds_qos_t* state_reader_qos(Nanos deadline) {
  dds_qos_t* q = state_qos(std::max(deadline, kOfferedDeadline));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 8);
  return q;
}
dds_qos_t* observe_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  return q;
}
dds_qos_t* control_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

void on_channel(dds_entity_t, void* arg) { static_cast<DdsEndpoint::Impl*>(arg)->deliver(); }
void on_view(dds_entity_t, void* arg) { static_cast<DdsEndpoint::Impl*>(arg)->deliver_view(); }

}  // namespace

DdsEndpoint::DdsEndpoint(Role role, std::unique_ptr<Impl> impl) : role_(role), impl_(std::move(impl)) {}
DdsEndpoint::~DdsEndpoint() = default;

std::unique_ptr<DdsEndpoint> DdsEndpoint::open(Role role, const DdsOptions& o, std::string& error) {
  if (o.domain < 0 || o.domain > 232) {
    error = "--domain must be 0 to 232 (ROS 2's domain ids; got " + std::to_string(o.domain) + ")";
    return nullptr;
  }
  if (std::string bad = check_namespace(o.topic_namespace); !bad.empty()) {
    error = bad;
    return nullptr;
  }
  for (const std::string& p : o.peers) {
    if (!p.empty() && p.front() == '-') {
      error = "--peer '" + printable(p) + "' looks like a flag: give the other machine's host name or address after --peer";
      return nullptr;
    }
    // an address or a name this machine can look up (IPv4: Cyclone's UDP here)
    addrinfo hints{};
    hints.ai_family = AF_INET;
    addrinfo* found = nullptr;
    const bool bad_chars = p.empty() || p.find_first_of("<>\"&' \t\r\n:") != std::string::npos;
    if (bad_chars || getaddrinfo(p.c_str(), nullptr, &hints, &found) != 0) {
      if (found) freeaddrinfo(found);
      error = "--peer '" + printable(p) + "' is not an IPv4 address or a host name this machine can look up";
      return nullptr;
    }
    freeaddrinfo(found);
  }
  auto impl = std::make_unique<Impl>();
  impl->options = o;
  impl->names = topic_names(o.topic_namespace);
  std::string xml;
  if (!o.config_file.empty()) {
    std::ifstream f(o.config_file);
    if (!f) {
      error = "cannot read the DDS configuration " + o.config_file + " (" + std::strerror(errno) + ")";
      return nullptr;
    }
    std::stringstream ss;
    ss << f.rdbuf();
    xml = ss.str();
  }
  if (o.loopback || !o.peers.empty()) xml += config_xml(o);
  // Cyclone reads CYCLONEDDS_URI itself only for a domain it makes on its
  // own: the one made here starts from Falconry's defaults, then it, so a
  // user's settings hold (the fragments after it, --dds-config's and then
  // --loopback's or --peer's, win)
  if (const char* env = std::getenv("CYCLONEDDS_URI"); env && *env) xml = std::string(env) + (xml.empty() ? "" : ",") + xml;
  xml = defaults_xml() + (xml.empty() ? "" : ",") + xml;
  {
    // a domain this process has already made (both ends in one process) keeps its configuration
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(o.domain), xml.c_str());
    if (d > 0) impl->domain = d;
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {
      // what went into it, so the message names only what was given
      std::string sources;
      auto add = [&sources](const std::string& what) { sources += (sources.empty() ? "" : ", ") + what; };
      if (const char* env = std::getenv("CYCLONEDDS_URI"); env && *env) add("CYCLONEDDS_URI ('" + printable(env) + "')");
      if (!o.config_file.empty()) add("the file given to --dds-config");
      if (!o.peers.empty()) add("each --peer");
      error = std::string("Cyclone DDS refused its configuration (") + dds_strretcode(d) + "): check " +
              (sources.empty() ? std::string("Cyclone's installation") : sources);
      return nullptr;
    }
  }
  impl->participant = dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr);
  if (impl->participant < 0) {
    error = std::string("cannot join DDS domain ") + std::to_string(o.domain) + ": " +
            dds_strretcode(impl->participant) +
            " (is a network interface up? CYCLONEDDS_URI and --dds-config name Cyclone's configuration)";
    impl->participant = 0;
    return nullptr;
  }
  Impl& m = *impl;
  const TopicNames& n = m.names;
  const dds_entity_t t_pose = m.topic(&geometry_msgs_msg_dds__PoseStamped__desc, n.master_pose, error);
  const dds_entity_t t_twist = m.topic(&geometry_msgs_msg_dds__TwistStamped__desc, n.master_twist, error);
  const dds_entity_t t_mchannel = m.topic(&falconry_msgs_msg_dds__ChannelState__desc, n.master_channel, error);
  const dds_entity_t t_wrench = m.topic(&geometry_msgs_msg_dds__WrenchStamped__desc, n.slave_wrench, error);
  const dds_entity_t t_schannel = m.topic(&falconry_msgs_msg_dds__ChannelState__desc, n.slave_channel, error);
  const dds_entity_t t_spose = m.topic(&geometry_msgs_msg_dds__PoseStamped__desc, n.slave_pose, error);
  const dds_entity_t t_joints = m.topic(&sensor_msgs_msg_dds__JointState__desc, n.slave_joints, error);
  const dds_entity_t t_coupling = m.topic(&falconry_msgs_msg_dds__CouplingState__desc, n.slave_coupling, error);
  const dds_entity_t t_view = m.topic(&falconry_msgs_msg_dds__SceneView__desc, n.slave_view, error);
  const dds_entity_t t_session = m.topic(&falconry_msgs_msg_dds__SessionState__desc, n.session, error);
  const dds_entity_t t_params = m.topic(&falconry_msgs_msg_dds__ParamSet__desc, n.params, error);
  if (!error.empty()) return nullptr;
  m.role = role;
  dds_qos_t* state = state_qos(kOfferedDeadline);
  dds_qos_t* state_in = state_reader_qos(o.deadline);
  dds_qos_t* observe = observe_qos();
  dds_listener_t* channel_listener = dds_create_listener(&m);
  dds_lset_data_available(channel_listener, on_channel);
  dds_listener_t* view_listener = dds_create_listener(&m);
  dds_lset_data_available(view_listener, on_view);
  dds_qos_t* control = control_qos();
  if (role == Role::kMaster) {
    m.w_pose = dds_create_writer(m.participant, t_pose, state, nullptr);
    m.w_twist = dds_create_writer(m.participant, t_twist, state, nullptr);
    m.w_channel = dds_create_writer(m.participant, t_mchannel, state, nullptr);
    m.r_channel = dds_create_reader(m.participant, t_schannel, state_in, channel_listener);
    m.w_params = dds_create_writer(m.participant, t_params, control, nullptr);
    m.r_view = dds_create_reader(m.participant, t_view, observe, view_listener);
  } else {
    m.r_channel = dds_create_reader(m.participant, t_mchannel, state_in, channel_listener);
    m.w_wrench = dds_create_writer(m.participant, t_wrench, state, nullptr);
    m.w_channel = dds_create_writer(m.participant, t_schannel, state, nullptr);
    m.w_slave_pose = dds_create_writer(m.participant, t_spose, observe, nullptr);
    m.w_joints = dds_create_writer(m.participant, t_joints, observe, nullptr);
    m.w_coupling = dds_create_writer(m.participant, t_coupling, observe, nullptr);
    m.r_params = dds_create_reader(m.participant, t_params, control, nullptr);
    m.w_view = dds_create_writer(m.participant, t_view, observe, nullptr);
  }
  m.w_session = dds_create_writer(m.participant, t_session, control, nullptr);
  // keep one per end: the reader hears its own end's writer too, and skips it by role
  dds_qos_t* sessions = dds_create_qos();
  dds_copy_qos(sessions, control);
  dds_qset_history(sessions, DDS_HISTORY_KEEP_LAST, 4);
  m.r_session = dds_create_reader(m.participant, t_session, sessions, nullptr);
  dds_delete_qos(sessions);
  dds_delete_qos(state);
  dds_delete_qos(state_in);
  dds_delete_qos(observe);
  dds_delete_listener(channel_listener);
  dds_delete_listener(view_listener);
  dds_delete_qos(control);
  for (dds_entity_t e : {m.w_channel, m.r_channel, m.w_session, m.r_session})
    if (e < 0) {
      error = std::string("cannot create the DDS readers and writers: ") + dds_strretcode(e);
      return nullptr;
    }
  m.out_channel.header.frame_id = frame(kMasterFrame);
  m.writer = std::thread([&m] { m.run_writer(); });
  return std::unique_ptr<DdsEndpoint>(new DdsEndpoint(role, std::move(impl)));
}

void DdsEndpoint::send(const MasterPacket& p) {
  Impl& m = *impl_;
  Outgoing& o = m.spare;
  o.master = true;
  o.m = p;
  o.queued = std::chrono::steady_clock::now();
  if (m.outgoing.try_push(o)) m.wake_writer();
  else ++m.ros_dropped;
}

void DdsEndpoint::send(const SlavePacket& p, const CouplingInfo* coupling) {
  Impl& m = *impl_;
  Outgoing& o = m.spare;
  o.master = false;
  o.s = p;
  o.queued = std::chrono::steady_clock::now();
  o.has_coupling = coupling != nullptr;
  if (coupling) o.coupling = *coupling;
  if (m.outgoing.try_push(o)) m.wake_writer();
  else ++m.ros_dropped;
}

void DdsEndpoint::Impl::write_channel(const MasterPacket& p) {
  ChannelState& c = out_channel;
  c.header.stamp = wall_stamp();
  put_stamp(c, p.stamp);
  put_channel(c, p.channel);
  c.buttons = p.buttons;
  c.degrees_of_freedom = p.degrees_of_freedom;
  put(c.pose, p.position_m, p.orientation);
  put(c.twist.linear, p.velocity_m_s);
  put(c.twist.angular, p.angular_velocity_rad_s);
  dds_write(w_channel, &c);
}

void DdsEndpoint::Impl::write_channel(const SlavePacket& p) {
  ChannelState& c = out_channel;
  c.header.stamp = wall_stamp();
  put_stamp(c, p.stamp);
  put_channel(c, p.channel);
  c.faults = p.faults;
  put(c.wrench.force, p.force_N);
  put(c.wrench.torque, p.torque_Nm);
  dds_write(w_channel, &c);
}

void DdsEndpoint::Impl::write_master(const MasterPacket& p) {
  write_channel(p);
  const builtin_interfaces_msg_dds__Time_ stamp = wall_stamp();
  PoseStamped out_pose{};
  out_pose.header = {stamp, frame(kMasterFrame)};
  put(out_pose.pose, p.position_m, p.orientation);
  dds_write(w_pose, &out_pose);
  TwistStamped out_twist{};
  out_twist.header = {stamp, frame(kMasterFrame)};
  put(out_twist.twist.linear, p.velocity_m_s);
  put(out_twist.twist.angular, p.angular_velocity_rad_s);
  dds_write(w_twist, &out_twist);
}

void DdsEndpoint::Impl::write_slave(const SlavePacket& p, const CouplingInfo* coupling) {
  Impl& m = *this;
  write_channel(p);
  const builtin_interfaces_msg_dds__Time_ stamp = wall_stamp();
  WrenchStamped out_wrench{};
  out_wrench.header = {stamp, frame(kMasterFrame)};
  put(out_wrench.wrench.force, p.force_N);
  put(out_wrench.wrench.torque, p.torque_Nm);
  dds_write(w_wrench, &out_wrench);
  if (++m.observe_tick < kObserveEvery) return;
  m.observe_tick = 0;
  PoseStamped out_pose{};
  out_pose.header = {stamp, frame(kSlaveFrame)};
  put(out_pose.pose, p.tool_position_m, p.tool_orientation);
  dds_write(m.w_slave_pose, &out_pose);
  static const std::array<const char*, 6> kJointNames{"joint1", "joint2", "joint3", "joint4", "joint5", "joint6"};
  std::array<double, 6> q = p.joints_rad;
  JointState js{};
  js.header = {stamp, frame(kSlaveFrame)};
  js.name = {6, 6, const_cast<char**>(kJointNames.data()), false};
  js.position = {6, 6, q.data(), false};
  dds_write(m.w_joints, &js);
  if (coupling) {
    CouplingState cs{};
    cs.header = {stamp, frame(kSlaveFrame)};
    cs.scheme = coupling->scheme;
    cs.share = coupling->share;
    put(cs.master_target, coupling->master_target_m, coupling->master_target_q);
    put(cs.reference, coupling->reference_m, coupling->reference_q);
    put(cs.tool, coupling->tool_m, coupling->tool_q);
    put(cs.sensor.force, coupling->sensor_force_N);
    put(cs.sensor.torque, coupling->sensor_torque_Nm);
    cs.depth_m = coupling->depth_m;
    dds_write(m.w_coupling, &cs);
  }
}

void DdsEndpoint::send_view(const std::string& scene, const std::byte* view, std::size_t bytes) {
  Impl& m = *impl_;
  if (++m.view_tick < kViewEvery || bytes > kSceneViewBytes) return;
  m.view_tick = 0;
  // the writer thread has taken the last one (or it is dropped: a view is only for the eye)
  if (m.view_pending.load(std::memory_order_acquire)) return;
  if (m.view_scene.empty()) m.view_scene = scene;  // once: no allocation after the first
  std::memcpy(m.view_out.bytes.data(), view, bytes);
  m.view_out.size = bytes;
  m.view_pending.store(true, std::memory_order_release);
  m.wake_writer();
}

void DdsEndpoint::Impl::write_view() {
  SceneView v{};
  v.header = {wall_stamp(), frame(kSlaveFrame)};
  v.scene = const_cast<char*>(view_scene.c_str());
  v.view = {static_cast<std::uint32_t>(view_out.size), static_cast<std::uint32_t>(view_out.size),
            reinterpret_cast<std::uint8_t*>(view_out.bytes.data()), false};
  dds_write(w_view, &v);
}

void DdsEndpoint::Impl::deliver_view() {
  void* samples[1] = {nullptr};
  dds_sample_info_t info[1];
  while (dds_take(r_view, samples, info, 1, 1) > 0) {
    const auto* v = static_cast<const SceneView*>(samples[0]);
    if (info[0].valid_data && v->view._length <= kSceneViewBytes) {
      ViewSlot& slot = views.back();
      std::memcpy(slot.bytes.data(), v->view._buffer, v->view._length);
      slot.size = v->view._length;
      views.publish();
      views_in.fetch_add(1, std::memory_order_release);
    }
    dds_return_loan(r_view, samples, 1);
  }
}

bool DdsEndpoint::take_view(std::byte* view, std::size_t bytes) {
  Impl& m = *impl_;
  const std::uint64_t in = m.views_in.load(std::memory_order_acquire);
  if (in == m.views_taken) return false;
  m.views_taken = in;
  m.views.update();
  const ViewSlot& slot = m.views.front();
  // a view of another size is another scene's (or another build's): not drawn
  if (slot.size != bytes) return false;
  std::memcpy(view, slot.bytes.data(), bytes);
  return true;
}

void DdsEndpoint::Impl::deliver() {
  // every channel state that came: each is a packet
  for (int guard = 0; guard < 64; ++guard) {
    void* samples[1] = {&channel};
    dds_sample_info_t info[1];
    if (dds_take(r_channel, samples, info, 1, 1) <= 0) break;
    if (!info[0].valid_data) continue;
    if (role == DdsEndpoint::Role::kMaster) {
      SlavePacket p;
      p.stamp = get_stamp(channel);
      p.channel = get_channel(channel);
      p.faults = channel.faults;
      p.force_N = finite(get(channel.wrench.force));
      p.torque_Nm = finite(get(channel.wrench.torque));
      from_slave.push(p);
    } else {
      MasterPacket p;
      p.stamp = get_stamp(channel);
      p.channel = get_channel(channel);
      p.buttons = channel.buttons;
      p.degrees_of_freedom =
          channel.degrees_of_freedom == 6 || channel.degrees_of_freedom == 5 ? channel.degrees_of_freedom : 3;
      p.position_m = finite(get(channel.pose.position));
      p.orientation = get(channel.pose.orientation);
      p.velocity_m_s = finite(get(channel.twist.linear));
      p.angular_velocity_rad_s = finite(get(channel.twist.angular));
      from_master.push(p);
    }
    arrived.release();
  }
}

bool DdsEndpoint::take(SlavePacket& p) {
  if (std::optional<SlavePacket> got = impl_->from_slave.pop()) {
    p = *got;
    return true;
  }
  return false;
}

bool DdsEndpoint::take(MasterPacket& p) {
  if (std::optional<MasterPacket> got = impl_->from_master.pop()) {
    p = *got;
    return true;
  }
  return false;
}

bool DdsEndpoint::wait(Nanos timeout) {
  if (impl_->from_master.size() + impl_->from_slave.size() > 0) return true;
  return impl_->arrived.try_acquire_for(timeout);
}

DdsStatus DdsEndpoint::status() {
  Impl& m = *impl_;
  DdsStatus s;
  dds_requested_deadline_missed_status_t missed{};
  if (dds_get_requested_deadline_missed_status(m.r_channel, &missed) == DDS_RETCODE_OK) s.deadline_missed = missed.total_count;
  dds_liveliness_changed_status_t alive{};
  if (dds_get_liveliness_changed_status(m.r_channel, &alive) == DDS_RETCODE_OK) s.peers_alive = alive.alive_count;
  dds_publication_matched_status_t matched{};
  if (dds_get_publication_matched_status(m.w_channel, &matched) == DDS_RETCODE_OK) s.matched = matched.current_count;
  s.queue_dropped = m.ros_dropped + m.from_master.dropped() + m.from_slave.dropped();
  return s;
}

void DdsEndpoint::announce(const SessionInfo& mine) {
  SessionState s{};
  s.header = {wall_stamp(), frame(kMasterFrame)};
  s.role = const_cast<char*>(mine.role.c_str());
  s.state = const_cast<char*>(mine.state.c_str());
  s.scene = const_cast<char*>(mine.scene.c_str());
  s.channel = static_cast<std::uint8_t>(mine.channel);
  s.rate_hz = mine.rate_hz;
  s.wave_impedance_n_s_m = mine.wave_impedance_N_s_m;
  s.wave_impedance_nm_s_rad = mine.wave_impedance_Nm_s_rad;
  s.deadline_s = mine.deadline_s;
  s.protocol = mine.protocol;
  dds_write(impl_->w_session, &s);
}

bool DdsEndpoint::peer(SessionInfo& theirs) {
  const char* other = role_ == Role::kMaster ? "slave" : "master";
  bool got = false;
  // read (not take): the newest of each end stays for the next call
  void* samples[4] = {nullptr, nullptr, nullptr, nullptr};
  dds_sample_info_t info[4];
  const dds_return_t n = dds_read(impl_->r_session, samples, info, 4, 4);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!info[i].valid_data) continue;
    const auto* s = static_cast<const SessionState*>(samples[i]);
    if (!s->role || std::strcmp(s->role, other) != 0) continue;
    theirs.role = s->role;
    theirs.state = s->state ? s->state : "";
    theirs.scene = s->scene ? s->scene : "";
    theirs.channel = s->channel <= 2 ? static_cast<ChannelKind>(s->channel) : ChannelKind::kDirect;
    theirs.rate_hz = s->rate_hz;
    theirs.wave_impedance_N_s_m = s->wave_impedance_n_s_m;
    theirs.wave_impedance_Nm_s_rad = s->wave_impedance_nm_s_rad;
    theirs.deadline_s = s->deadline_s;
    theirs.protocol = s->protocol;
    got = true;
  }
  if (n > 0) dds_return_loan(impl_->r_session, samples, n);
  return got;
}

void DdsEndpoint::set_param_keys(const std::vector<std::string>& keys) {
  Impl& m = *impl_;
  m.param_keys = keys;
  if (m.param_keys.size() > kSnapshotParams) m.param_keys.resize(kSnapshotParams);
  m.param_key_ptrs.clear();
  for (const std::string& k : m.param_keys) m.param_key_ptrs.push_back(const_cast<char*>(k.c_str()));
}

void DdsEndpoint::send_params(const std::array<double, kSnapshotParams>& values, std::uint64_t session) {
  Impl& m = *impl_;
  m.params_out.back() = {values, session};
  m.params_out.publish();
  m.params_pending.store(true, std::memory_order_release);
  m.wake_writer();
}

void DdsEndpoint::Impl::write_params() {
  params_out.update();
  std::array<double, kSnapshotParams> v = params_out.front().values;
  const auto n = static_cast<std::uint32_t>(param_key_ptrs.size());
  ParamSet p{};
  p.header = {wall_stamp(), frame(kMasterFrame)};
  p.set_seq = ++params_seq;
  p.session = params_out.front().session;
  p.keys = {n, n, param_key_ptrs.data(), false};
  p.values = {n, n, v.data(), false};
  dds_write(w_params, &p);
}

bool DdsEndpoint::take_params(std::uint64_t from, std::vector<std::string>& keys, std::vector<double>& values,
                              std::uint64_t& refused) {
  void* samples[1] = {nullptr};
  dds_sample_info_t info[1];
  bool got = false;
  while (dds_take(impl_->r_params, samples, info, 1, 1) > 0) {
    const auto* p = static_cast<const ParamSet*>(samples[0]);
    if (info[0].valid_data && p->session != from) ++refused;
    else if (info[0].valid_data && p->keys._length == p->values._length) {
      keys.clear();
      values.clear();
      for (std::uint32_t i = 0; i < p->keys._length; ++i) {
        keys.emplace_back(p->keys._buffer[i] ? p->keys._buffer[i] : "");
        values.push_back(p->values._buffer[i]);
      }
      got = true;
    }
    dds_return_loan(impl_->r_params, samples, 1);
  }
  return got;
}

}  // namespace falconry::engine::net
