// What a left-drag of the mouse does to the emulated hand's target, as the
// window applies it: one function, so a test can play the window's mouse
// exactly (whole pixels, the scene's resolution) without a window.
#pragma once

#include "core/eigen_types.hpp"
#include "devices/emulation/operator_hand.hpp"
#include "scenes/scene.hpp"

namespace falconry::app {

// the view's axes in the device frame: right and up on the screen, back toward the viewer
struct ViewAxes {
  Vec3 right = Vec3::UnitY(), up = Vec3::UnitZ(), back = Vec3::UnitX();
};

// A drag of (dx, dy) pixels (y down, as the screen counts): in the view plane,
// or where the scene asks (drag_tilts) in the floor plane, screen up being
// away from the viewer, turning a 5/6-DOF tool (`tool_turns`) as the plate's
// lever would: right lowers the right edge, away the far one.
void left_drag(devices::HandPose& target, const scenes::MouseMapping& mapping, double sensitivity, bool tool_turns,
               const ViewAxes& view, double dx_px, double dy_px);

// A right-drag of (dx, dy) pixels turns the tool about the view's up and
// right axes; a push of `px` pixels' worth moves the grip away from the
// viewer (the wheel gives 16 a notch). The mouse's and the gamepad's alike.
void right_drag(devices::HandPose& target, const scenes::MouseMapping& mapping, double sensitivity,
                const ViewAxes& view, double dx_px, double dy_px);
void push_away(devices::HandPose& target, const scenes::MouseMapping& mapping, double sensitivity,
               const ViewAxes& view, double px);

// A gamepad's stick as a drag: full tilt moves as fast as kStickPixelsPerS
// pixels a second of mouse, a stick inside kStickDeadZone moves nothing (a
// resting stick never reads exactly zero), and between them the speed grows
// with the square of the tilt past the dead zone, for fine control near rest
// (chosen, as game controllers are usually shaped). y down, as the screen's.
inline constexpr double kStickDeadZone = 0.15, kStickPixelsPerS = 200.0;
struct StickDrag {
  double dx_px = 0.0, dy_px = 0.0;
};
StickDrag stick_drag(double x, double y, double dt_s);

// A mouse button's drag counts the motion made while it was held since the
// last frame: the frame it goes down in carries the pointer's travel from
// before the press (a move and a press between two frames once jumped the
// grip 60 mm).
struct HeldButton {
  bool was_down = false;
  bool drags(bool down) {
    const bool held = down && was_down;
    was_down = down;
    return held;
  }
};

// The mouse's aim kept within `lead_m` of where the grip is: a hand that aims
// past what the device can reach (the stylus' sphere, a wall) pushes at most
// its stiffness times this, not ever harder, and its aim comes back with the
// grip instead of staying out of reach.
void keep_within_reach(devices::HandPose& target, const Vec3& grip_m, double lead_m);
// the lead for a hand whose grips (`grips` of them: the stylus is held by
// both its own) each hold with `stiffness_N_m`, under a force limit: nine
// tenths of the limit at full lead
inline double mouse_lead_m(double stiffness_N_m, int grips, double max_force_N) {
  return 0.9 * max_force_N / (grips * stiffness_N_m);
}

}  // namespace falconry::app
