#include "app/mouse_drag.hpp"

#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"

namespace falconry::app {

void left_drag(devices::HandPose& target, const scenes::MouseMapping& m, double sensitivity, bool tool_turns,
               const ViewAxes& view, double dx, double dy) {
  const double metres_per_px = sensitivity * m.metres_per_px, rad_per_px = sensitivity * m.rad_per_px;
  if (!m.drag_tilts) {
    target.position_m += metres_per_px * (dx * view.right - dy * view.up);
    return;
  }
  const Vec3 right = Vec3(view.right.x(), view.right.y(), 0.0).normalized(),
             away = Vec3(-view.back.x(), -view.back.y(), 0.0).normalized();
  const Vec3 d = dx * right - dy * away;
  if (tool_turns)
    target.orientation = (rotation_exp(rad_per_px * Vec3(-d.y(), d.x(), 0.0)) * target.orientation).normalized();
  else
    target.position_m += metres_per_px * d;
}

void right_drag(devices::HandPose& target, const scenes::MouseMapping& m, double sensitivity, const ViewAxes& view,
                double dx, double dy) {
  const double rad_per_px = sensitivity * m.rad_per_px;
  target.orientation = (Eigen::AngleAxisd(rad_per_px * dx, view.up) * Eigen::AngleAxisd(rad_per_px * dy, view.right) *
                        target.orientation)
                           .normalized();
}

void push_away(devices::HandPose& target, const scenes::MouseMapping& m, double sensitivity, const ViewAxes& view,
               double px) {
  target.position_m -= (sensitivity * m.metres_per_px * px) * view.back;
}

StickDrag stick_drag(double x, double y, double dt_s) {
  const double r = std::hypot(x, y);
  if (!(r > kStickDeadZone) || !(dt_s > 0.0)) return {};
  const double u = std::min(1.0, (r - kStickDeadZone) / (1.0 - kStickDeadZone));
  const double speed = kStickPixelsPerS * u * u / r;  // along the stick's direction
  return {speed * x * dt_s, speed * y * dt_s};
}

void keep_within_reach(devices::HandPose& target, const Vec3& grip_m, double lead_m) {
  const Vec3 lead = target.position_m - grip_m;
  if (lead.norm() > lead_m) target.position_m = grip_m + lead * (lead_m / lead.norm());
}

}  // namespace falconry::app
