// The scripted player of the ball-and-beam game: one who keeps the ball
// centred, leaning into the torque they feel (headless runs, the experiment).
#pragma once

#include "devices/emulation/operator_hand.hpp"

namespace falconry::scenes {

class BallBeamScene;

// it runs on the haptic thread, as the scene does, and reads the scene's state
devices::PoseTrajectory ball_beam_player(BallBeamScene& scene);

}  // namespace falconry::scenes
