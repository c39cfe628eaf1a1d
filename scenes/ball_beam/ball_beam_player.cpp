#include "scenes/ball_beam/ball_beam_player.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/rotation.hpp"
#include "scenes/ball_beam/ball_beam.hpp"

namespace falconry::scenes {

// A player who steers the ball round a circle on the plate, as seed 001's
// operator keeps balancing and moving the ball: both tilt axes carry torque
// all the time. The circle: 7 cm about the centre, a lap every 8 s (chosen:
// the ball a third of the way to the edge, and both joints' torques swinging
// through more than half a lap in every 5 s window), reached on a 3 s
// spiral out from the centre where the ball drops. Outer loop: a PD law on the ball's place
// about the path, plus the path's own acceleration, gives the acceleration
// wanted, hence the tilt that gives it on a rolling ball (a = 5/7 g sin
// tilt). Inner loop: the displayed torque pushes the hand, so the hand's aim
// is corrected by the integral of the plate's tilt error, as a person leans
// into a load they feel. Gains chosen for about a second to settle; the
// inner loop slower (6 to 15 /s): at 30 /s it oscillated against the
// device's and the plate's lag.
devices::PoseTrajectory ball_beam_player(BallBeamScene& scene) {
  struct Aim {
    Vec3 correction = Vec3::Zero();  // rotation vector added to the wanted tilt
    double last_t = -1.0;
  };
  auto aim = std::make_shared<Aim>();
  return [&scene, aim](double t) {
    const Vec3 p = scene.ball_on_plate_m(), v = scene.ball_velocity_m_s();
    const double kp = 4.0, kd = 4.0, roll = 5.0 / 7.0 * 9.81;
    constexpr double kRadius_m = 0.07, kLap_s = 8.0, kSpiral_s = 3.0;
    const double w = 2.0 * M_PI / kLap_s, since = scene.round_s();
    const double r = scene.ball_waiting() ? 0.0 : kRadius_m * std::min(1.0, since / kSpiral_s);
    const Vec3 along(std::cos(w * since), std::sin(w * since), 0.0), across(-along.y(), along.x(), 0.0);
    const Vec3 p_path = r * along, v_path = r * w * across, a_path = -w * w * p_path;
    // the wrist's hand (1.5 N m/rad) gives more under the torque it feels than
    // the stylus' two grips (about 3.4 N m/rad): it leans in faster
    const double ki = scene.degrees_of_freedom() == 6 ? 15.0 : 6.0;
    const Vec3 a = a_path - kp * (p - p_path) - kd * (v - v_path);
    const double ty = std::clamp(a.x() / roll, -0.3, 0.3), tx = std::clamp(-a.y() / roll, -0.3, 0.3);
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(tx, Vec3::UnitX()) * Eigen::AngleAxisd(ty, Vec3::UnitY()));
    // each emulator calls this from its own substeps, a little out of step
    // with the other's: integrate over the newest time seen, not over calls
    const double dt = aim->last_t < 0.0 ? 0.0 : std::clamp(t - aim->last_t, 0.0, 0.01);
    aim->last_t = std::max(aim->last_t, t);
    const Vec3 error = rotation_log((tilt * scene.plate_orientation().conjugate()).normalized());
    aim->correction = (aim->correction + ki * dt * Vec3(error.x(), error.y(), 0.0)).cwiseMax(-0.4).cwiseMin(0.4);
    const Eigen::Quaterniond aimed = rotation_exp(aim->correction) * tilt;
    if (scene.degrees_of_freedom() < 5)
      return devices::HandPose(scene.grip_for_tilt(aimed), Eigen::Quaterniond::Identity());
    return devices::HandPose(Vec3::Zero(), scene.hand_for_tilt(aimed));
  };
}

}  // namespace falconry::scenes
