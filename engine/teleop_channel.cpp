#include "engine/teleop_channel.hpp"

#include <algorithm>
#include <atomic>
#include <random>
#include <cmath>

#include "core/low_pass.hpp"
#include "core/rotation.hpp"

namespace falconry::engine {

namespace {

// the master's velocity and angular velocity, from its poses (chosen: the
// needle's 30 Hz, which its coupling's damper reads the same way)
constexpr double kRateCutoffHz = 30.0;

Vec3 head(const std::array<double, 6>& w) { return Vec3(w[0], w[1], w[2]); }
Vec3 tail(const std::array<double, 6>& w) { return Vec3(w[3], w[4], w[5]); }
std::array<double, 6> join(const Vec3& a, const Vec3& b) { return {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()}; }

// The TDPA's share of a step the slave side's command may take: all of it
// when it puts energy into the channel (work >= 0) or when what the master
// has put in covers it; else the part that uses up what is left.
double admissible(double work_J, const EnergyFlow& flow, double remote_in_J, double reservoir_J) {
  if (work_J >= 0.0) return 1.0;
  const double budget = remote_in_J + reservoir_J - flow.out_J;
  if (budget >= -work_J) return 1.0;
  return std::max(0.0, budget) / -work_J;
}

// The TDPA's controller on the master's port: the force `f` about to be held
// for a period while the port moves `step`, with `budget_J` what the slave
// has put in that has not yet left here. When the force would hand the hand
// more than that, a damper takes the force's part along the motion away, as
// much as it must, no more than all of it and no more than the passivity
// controller's largest damper (`cap`): the controller takes force away and
// never adds any (chosen over Ryu et al.'s unbounded damper, which at a
// near-still hand asks for a large force on a velocity that is mostly the
// encoders' noise, and held over the next period against the reversed
// motion makes the very energy it was to take out: a buzz). The cap matters
// most at a hand that has not moved: the kinematics' iterations still move
// its pose by picometres, and a damper free to take all the force along
// such a step takes the whole force away for nothing. Returns the damping;
// `f` is changed.
double master_damper(Vec3& f, const Vec3& step, double period_s, double budget_J, double cap) {
  const double out = f.dot(step);  // the work this force would do on the hand
  const double moved = step.squaredNorm();
  if (moved <= 0.0 || out <= 0.0) return 0.0;
  const double need = out - std::max(0.0, budget_J);
  if (need <= 0.0) return 0.0;
  const double alpha = passivity_damper(need, step, period_s, std::min(cap, out * period_s / moved));
  f -= alpha * step / period_s;
  return alpha;
}

}  // namespace

const char* to_string(ChannelKind k) { return kChannelNames[static_cast<std::size_t>(k)].data(); }

bool parse_channel(std::string_view name, ChannelKind& kind) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i)
    if (name == kChannelNames[i]) {
      kind = static_cast<ChannelKind>(i);
      return true;
    }
  return false;
}

// --- LinkMonitor ---

std::uint64_t new_session_id() {
  static std::atomic<std::uint64_t> counter{0};
  std::random_device rd;
  const std::uint64_t id = (std::uint64_t{rd()} << 32) ^ rd() ^ (counter.fetch_add(1) * 0x9E3779B97F4A7C15ull);
  return id ? id : 1;
}

namespace {
// how fast the fastest transit is let up: 100 us a second (100 ppm, beyond
// any two clocks' drift), so a sample held 50 ms stands out for minutes
constexpr double kTransitLetUp = 1e-4;
}  // namespace

LinkMonitor::Arrival LinkMonitor::arrive(const PacketStamp& stamp, Nanos now) {
  Arrival what = Arrival::kUse;
  if (following_ && stamp.session != peer_session_) {
    // another end while ours is up: not followed
    if (!down(now)) {
      ++foreign_;
      return Arrival::kForeign;
    }
    // ours has gone: this is its successor (a restart)
    lost_before_ += lost();
    session_received_ = 0;
    what = Arrival::kNewSession;
  }
  if (!following_) what = Arrival::kNewSession;
  if (what == Arrival::kNewSession) {
    following_ = true;
    peer_session_ = stamp.session;
    ++sessions_;
    first_seq_ = stamp.seq;
    newest_ = PacketStamp{};
  }
  const double transit = to_seconds(now - stamp.sent);
  if (session_received_ > 0) {
    // RFC 3550 section 6.4.1: J += (|D| - J) / 16, D the change in transit time
    jitter_s_ += (std::abs(transit - last_transit_s_) - jitter_s_) / 16.0;
  }
  last_transit_s_ = transit;
  ++received_;
  ++session_received_;
  if (session_received_ > 1 && stamp.seq <= newest_.seq) {
    ++reordered_;
    return Arrival::kLate;
  }
  const double fastest = fastest_transit_s_ + kTransitLetUp * to_seconds(now - fastest_at_);
  if (session_received_ == 1 || transit < fastest) {
    fastest_transit_s_ = transit;
    fastest_at_ = now;
  } else if (transit - fastest > to_seconds(deadline_)) {
    // held past the deadline on its way (a queue of a stalled process): not
    // a sign the other end lives now; the later ones are still taken
    newest_ = stamp;
    ++reordered_;
    return Arrival::kLate;
  }
  newest_ = stamp;
  last_arrival_ = now;
  return what;
}

std::uint64_t LinkMonitor::lost() const {
  if (session_received_ == 0) return lost_before_;
  const std::uint64_t expected = newest_.seq - first_seq_ + 1;
  return lost_before_ + (expected > session_received_ ? expected - session_received_ : 0);
}

void LinkMonitor::echo(const PacketStamp& stamp, Nanos now) {
  if (stamp.echo_seq == 0) return;
  round_trip_s_ = std::max(0.0, to_seconds(now - stamp.echo_sent - stamp.echo_held));
  delay_s_ = 0.5 * round_trip_s_;
}

void LinkMonitor::stamp(PacketStamp& out, Nanos now) const {
  out.seq += 1;
  out.sent = now;
  out.peer_session = peer_session_;
  out.echo_seq = newest_.seq;
  out.echo_sent = newest_.sent;
  out.echo_held = ever() ? now - last_arrival_ : Nanos{0};
}

void LinkMonitor::watch(Nanos now) {
  const bool d = down(now);
  if (d && !was_down_ && ever()) ++drops_;
  was_down_ = d;
}

// --- WaveReceiver ---

void WaveReceiver::arrive(const std::array<double, 6>& wave, double period_s) {
  last_ = wave;
  double e = 0.0;
  for (double w : wave) e += 0.5 * w * w;
  received_J_ += e * period_s;
}

std::array<double, 6> WaveReceiver::take(double period_s) {
  std::array<double, 6> w = last_;
  double e = 0.0;
  for (double x : w) e += 0.5 * x * x * period_s;
  const double left = std::max(0.0, received_J_ - used_J_);
  if (e > left) {
    const double k = e > 0.0 ? std::sqrt(left / e) : 0.0;
    for (double& x : w) x *= k;
    e = left;
  }
  used_J_ += e;
  return w;
}

// --- MasterEndpoint ---

MasterEndpoint::MasterEndpoint(const ChannelSettings& settings) : settings_(settings), monitor_(settings.deadline) {
  out_.stamp.session = new_session_id();
}

void MasterEndpoint::restart_books() {
  energy_ = ChannelEnergy{};
  wave_ = WaveReceiver{};
  share_ = 0.0;
}

void MasterEndpoint::receive(const SlavePacket& p, Nanos now) {
  // a slave serving another master: for this one it is not there
  if (p.stamp.peer_session != 0 && p.stamp.peer_session != out_.stamp.session) {
    ++not_followed_;
    return;
  }
  const LinkMonitor::Arrival a = monitor_.arrive(p.stamp, now);
  if (a == LinkMonitor::Arrival::kLate || a == LinkMonitor::Arrival::kForeign) return;
  // a slave's first packet: the books start with it (nothing exchanged with
  // it yet; what went before, with no slave or another, is no budget of its)
  if (a == LinkMonitor::Arrival::kNewSession) restart_books();
  monitor_.echo(p.stamp, now);
  newest_ = p;
  received_ = Wrench{p.force_N, p.torque_Nm};
  // its energy counts once its books are against this session
  const bool ours = p.stamp.peer_session == out_.stamp.session;
  energy_.remote_in_J = ours ? p.channel.energy_in_J : 0.0;
  energy_.remote_in_rotation_J = ours ? p.channel.energy_in_rotation_J : 0.0;
  if (ours) wave_.arrive(p.channel.wave, p.channel.period_s);
}

Wrench MasterEndpoint::tick(const devices::DeviceSample& s, int dof, Nanos now, double T) {
  monitor_.watch(now);
  // the hand's work on the channel over the last period: the wrench rendered
  // through it against the port's rates of that tick (Ryu et al.'s count,
  // F(n) v(n) T, which the controller below keeps exactly: chosen over the
  // held wrench against the encoders' step, whose counts come in jumps of
  // 20 to 50 um that no damper set a tick before can foresee, so that every
  // jump out under a force would be a debt the controller pays in a pulse of
  // force taken away from a hand that has already stopped)
  energy_.translation.add(-displayed_.force_N.dot(velocity_) * period_s_);
  energy_.rotation.add(-displayed_.torque_Nm.dot(angular_velocity_) * period_s_);
  Vec3 step = Vec3::Zero(), turn = Vec3::Zero();
  if (has_pose_ && s.valid) {
    step = s.position_m - last_position_m_;
    turn = rotation_log((s.orientation * last_orientation_.conjugate()).normalized());
  }
  if (s.valid) {
    // the port's rates from its own poses, low-passed: their integral is the
    // pose's, low-passed, so the wave's slave, which integrates them, does not
    // drift from a device's velocity estimate that does not add up to its motion
    const double a = low_pass_factor(T, kRateCutoffHz);
    velocity_ += a * (step / T - velocity_);
    angular_velocity_ += a * (turn / T - angular_velocity_);
    last_position_m_ = s.position_m;
    last_orientation_ = s.orientation;
    has_pose_ = true;
  }

  const bool down = monitor_.down(now);
  share_ = down ? 0.0 : std::min(1.0, share_ + (settings_.ramp_s > 0.0 ? T / settings_.ramp_s : 1.0));
  const Vec3 v = velocity_, w = angular_velocity_;
  Wrench out;
  damping_N_s_m_ = damping_Nm_s_rad_ = held_back_N_ = 0.0;
  const double b = settings_.wave_impedance_N_s_m, br = settings_.wave_impedance_Nm_s_rad;
  switch (settings_.kind) {
    case ChannelKind::kDirect:
      out = received_;
      break;
    case ChannelKind::kTdpa: {
      out = received_;
      out.force_N *= share_;
      out.torque_Nm *= share_;
      // no more may leave here than the slave has put in and the reservoir
      // holds, by this tick's count
      damping_N_s_m_ = master_damper(out.force_N, v * T, T,
                                     energy_.remote_in_J + settings_.tdpa_reservoir_J - energy_.translation.out_J,
                                     kMaxControllerDamping_N_s_m);
      held_back_N_ = damping_N_s_m_ * v.norm();
      damping_Nm_s_rad_ = master_damper(
          out.torque_Nm, w * T, T,
          energy_.remote_in_rotation_J + settings_.tdpa_reservoir_rotation_J - energy_.rotation.out_J,
          kMaxControllerDamping_Nm_s_rad);
      break;
    }
    case ChannelKind::kWave: {
      // the force on the hand from the wave that came back: F = sqrt(2b) v - b xdot
      const std::array<double, 6> back = wave_.take(T);
      out.force_N = std::sqrt(2.0 * b) * head(back) - b * v;
      out.torque_Nm = std::sqrt(2.0 * br) * tail(back) - br * w;
      break;
    }
  }
  if (settings_.kind != ChannelKind::kTdpa) {
    out.force_N *= share_;
    out.torque_Nm *= share_;
  }
  if (dof < 5) out.torque_Nm.setZero();
  if (!s.valid) out = Wrench{};
  // what goes in the packet besides what the rendering decides
  MasterPacket& p = out_;
  monitor_.stamp(p.stamp, now);
  p.position_m = s.position_m;
  p.orientation = s.orientation;
  p.velocity_m_s = v;
  p.angular_velocity_rad_s = w;
  p.buttons = s.buttons;
  p.degrees_of_freedom = dof;
  p.channel.period_s = T;
  period_s_ = T;
  // until rendered() says otherwise, the wrench as asked for
  rendered(out);
  return out;
}

void MasterEndpoint::rendered(const Wrench& w) {
  displayed_ = w;
  MasterPacket& p = out_;
  p.channel.energy_in_J = energy_.translation.in_J;
  p.channel.energy_in_rotation_J = energy_.rotation.in_J;
  // the wave the master puts on: u = (b xdot + F_hand)/sqrt(2b), F_hand = -(what is displayed)
  const double b = settings_.wave_impedance_N_s_m, br = settings_.wave_impedance_Nm_s_rad;
  p.channel.wave = join((b * p.velocity_m_s - w.force_N) / std::sqrt(2.0 * b),
                        (br * p.angular_velocity_rad_s - w.torque_Nm) / std::sqrt(2.0 * br));
}

// --- SlaveEndpoint ---

SlaveEndpoint::SlaveEndpoint(const ChannelSettings& settings) : settings_(settings), monitor_(settings.deadline) {
  out_.stamp.session = new_session_id();
}

void SlaveEndpoint::receive(const MasterPacket& p, Nanos now) {
  const LinkMonitor::Arrival a = monitor_.arrive(p.stamp, now);
  if (a == LinkMonitor::Arrival::kLate || a == LinkMonitor::Arrival::kForeign) return;
  if (a == LinkMonitor::Arrival::kNewSession) {
    // a new master: the books start again; the command goes on from the pose
    // it holds (the TDPA brings it to the new master's as energy allows)
    energy_ = ChannelEnergy{};
    wave_ = WaveReceiver{};
  }
  monitor_.echo(p.stamp, now);
  newest_ = p;
  const bool ours = p.stamp.peer_session == out_.stamp.session;
  energy_.remote_in_J = ours ? p.channel.energy_in_J : 0.0;
  energy_.remote_in_rotation_J = ours ? p.channel.energy_in_rotation_J : 0.0;
  if (ours) wave_.arrive(p.channel.wave, p.channel.period_s);
  if (!started_) {
    // the command starts where the master is
    sample_.position_m = p.position_m;
    sample_.orientation = p.orientation;
    started_ = true;
  }
}

const devices::DeviceSample& SlaveEndpoint::command(Nanos now, double T) {
  monitor_.watch(now);
  sample_.valid = started_;
  if (!started_) return sample_;
  sample_.buttons = newest_.buttons;
  const Vec3 before = sample_.position_m;
  const Eigen::Quaterniond before_q = sample_.orientation;
  const double b = settings_.wave_impedance_N_s_m, br = settings_.wave_impedance_Nm_s_rad;
  if (monitor_.down(now)) {
    // the master is gone: hold the pose (the scene holds the slave where it is)
    sample_.velocity_m_s.setZero();
  } else {
    switch (settings_.kind) {
      case ChannelKind::kDirect:
        sample_.position_m = newest_.position_m;
        sample_.orientation = newest_.orientation;
        sample_.velocity_m_s = newest_.velocity_m_s;
        break;
      case ChannelKind::kTdpa: {
        // toward the master's pose (its drift included), as far as the energy
        // the master has put in pays for the work the step does on the slave side
        const Vec3 step = newest_.position_m - sample_.position_m;
        const double beta = admissible(returned_.force_N.dot(step), energy_.translation, energy_.remote_in_J,
                                       settings_.tdpa_reservoir_J);
        sample_.position_m += beta * step;
        sample_.velocity_m_s = beta * newest_.velocity_m_s;
        const Vec3 turn = rotation_log((newest_.orientation * sample_.orientation.conjugate()).normalized());
        const double beta_r =
            admissible(returned_.torque_Nm.dot(turn), energy_.rotation, energy_.remote_in_rotation_J,
                       settings_.tdpa_reservoir_rotation_J);
        sample_.orientation = (rotation_exp(beta_r * turn) * sample_.orientation).normalized();
        break;
      }
      case ChannelKind::kWave: {
        // The slave's side is matched to the channel: a damper b in parallel
        // with what the scene pushes back with (F_returned), so a wave that
        // meets free space is taken up, not reflected back to the master (an
        // unmatched end sends every wave back, and the master's device, its
        // hand and the round trip ring). The channel pushes the slave with
        // F = b xdot - F_returned, and u = (b xdot + F)/sqrt(2b) gives
        //   xdot = (sqrt(2b) u + F_returned)/(2b),  v = (b xdot - F)/sqrt(2b) = F_returned/sqrt(2b)
        const std::array<double, 6> u = wave_.take(T);
        const Vec3 xdot = (std::sqrt(2.0 * b) * head(u) + returned_.force_N) / (2.0 * b);
        const Vec3 wdot = (std::sqrt(2.0 * br) * tail(u) + returned_.torque_Nm) / (2.0 * br);
        sample_.position_m += xdot * T;
        sample_.velocity_m_s = xdot;
        sample_.orientation = (rotation_exp(wdot * T) * sample_.orientation).normalized();
        out_.channel.wave = join(returned_.force_N / std::sqrt(2.0 * b), returned_.torque_Nm / std::sqrt(2.0 * br));
        break;
      }
    }
  }
  if (settings_.kind != ChannelKind::kWave || monitor_.down(now)) out_.channel.wave = {};
  // the slave side's work on the channel as the command moved, against the wrench it held
  energy_.translation.add(returned_.force_N.dot(sample_.position_m - before));
  energy_.rotation.add(
      returned_.torque_Nm.dot(rotation_log((sample_.orientation * before_q.conjugate()).normalized())));
  return sample_;
}

void SlaveEndpoint::returned(const Wrench& w, const Vec3& tool_p, const Eigen::Quaterniond& tool_q,
                             const std::array<double, 6>& joints, std::uint32_t faults, Nanos now, double T) {
  returned_ = w;
  SlavePacket& p = out_;
  monitor_.stamp(p.stamp, now);
  p.force_N = w.force_N;
  p.torque_Nm = w.torque_Nm;
  p.tool_position_m = tool_p;
  p.tool_orientation = tool_q;
  p.joints_rad = joints;
  p.faults = faults;
  p.channel.energy_in_J = energy_.translation.in_J;
  p.channel.energy_in_rotation_J = energy_.rotation.in_J;
  p.channel.period_s = T;
}

namespace {
LinkFigures monitor_figures(const LinkMonitor& m, const ChannelSettings& c, const ChannelEnergy& e, Nanos now) {
  LinkFigures f;
  f.active = true;
  f.up = !m.down(now);
  f.channel = static_cast<std::uint8_t>(c.kind);
  f.delay_s = m.delay_s();
  f.jitter_s = m.jitter_s();
  f.age_s = m.ever() ? to_seconds(m.age(now)) : -1.0;
  f.received = m.received();
  f.lost = m.lost();
  f.reordered = m.reordered();
  f.drops = m.drops();
  f.foreign = m.foreign();
  f.peer_session = m.peer_session();
  f.sessions = m.sessions();
  f.energy_in_J = e.translation.in_J;
  f.energy_out_J = e.translation.out_J;
  f.remote_in_J = e.remote_in_J;
  return f;
}
}  // namespace

LinkFigures link_figures(const MasterEndpoint& m, Nanos now) {
  LinkFigures f = monitor_figures(m.monitor(), m.settings(), m.energy(), now);
  f.held_back_N = m.held_back_N();
  f.not_followed = m.not_followed();
  f.share = m.share();
  for (int i = 0; i < 3; ++i) f.remote_force_N[static_cast<std::size_t>(i)] = m.received_wrench().force_N[i];
  return f;
}

LinkFigures link_figures(const SlaveEndpoint& s, Nanos now) {
  LinkFigures f = monitor_figures(s.monitor(), s.settings(), s.energy(), now);
  f.slave = true;
  f.drift_m = s.drift_m();
  for (int i = 0; i < 3; ++i) f.slave_force_now_N[static_cast<std::size_t>(i)] = s.outgoing().force_N[i];
  return f;
}

}  // namespace falconry::engine
