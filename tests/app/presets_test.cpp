// Presets: a scene's live gains and the safety limits round-trip through a
// file, and a bad file changes nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/presets.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/wall/wall_scene.hpp"
#include "tests/support/session.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;
using testing::run_for;
using testing::run_until;
using testing::simulated;
using testing::temp;

TEST(Presets, RoundTripAndRefuseBadFilesWithoutChangingAnything) {
  scenes::WallScene wall;
  scenes::ParamValues v = wall.values();
  v[0] = 1500.0;
  engine::ForceLimits l;
  l.max_force_N = 5.0;
  const fs::path p = temp("preset.toml");
  ASSERT_TRUE(save_preset(p, wall, v, l));
  scenes::ParamValues back = wall.values();
  engine::ForceLimits lback;
  ASSERT_TRUE(load_preset(p, wall, back, lback));
  EXPECT_EQ(back[0], 1500.0);
  EXPECT_EQ(lback.max_force_N, 5.0);

  auto bad = [&](const std::string& text, const std::string& expect) {
    std::ofstream(p) << text;
    scenes::ParamValues keep = wall.values();
    engine::ForceLimits keep_l;
    const Status s = load_preset(p, wall, keep, keep_l);
    EXPECT_FALSE(s) << text;
    EXPECT_NE(s.message().find(expect), std::string::npos) << s.message();
    EXPECT_EQ(keep[0], 2000.0) << "nothing changed";
    EXPECT_EQ(keep_l.max_force_N, engine::ForceLimits{}.max_force_N);
  };
  bad("scene = \"wall\"\n[wall]\nstiffness_N_m = 99999.0\n", "stiffness_N_m");
  bad("scene = \"wall\"\n[wall]\nstifness_N_m = 100.0\n", "stifness_N_m");
  bad("scene = \"ball-beam\"\n", "ball-beam");
  bad("scene = \"wall\"\n[safety]\nmax_force_N = 100.0\n", "max_force_N");
  bad("scene = \"wall\"\n[wall\n", "preset");
  bad("scene = \"wa\\u0000ll\"\n", "for the scene 'wa\\u0000ll'");
  fs::remove(p);
}

// a named choice goes by its name, and only what can change while running is a preset's
TEST(Presets, AChoiceGoesByNameAndSetUpParametersAreRefused) {
  scenes::BallBeamScene game;
  const auto& params = game.params();
  std::size_t mode = params.size();
  for (std::size_t i = 0; i < params.size(); ++i)
    if (params[i].key == "feel.mode") mode = i;
  ASSERT_LT(mode, params.size());
  scenes::ParamValues v = game.values();
  v[mode] = 1.0;
  const fs::path p = temp("preset_choice.toml");
  ASSERT_TRUE(save_preset(p, game, v, engine::ForceLimits{}));
  std::ifstream f(p);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
  EXPECT_NE(text.find("[ball-beam.feel]"), std::string::npos) << text;
  EXPECT_NE(text.find("mode = \"analytic\""), std::string::npos) << text;
  scenes::ParamValues back = game.values();
  engine::ForceLimits l;
  ASSERT_TRUE(load_preset(p, game, back, l));
  EXPECT_EQ(back[mode], 1.0);
  std::ofstream(p) << "scene = \"ball-beam\"\n[ball-beam.ball]\nradius_m = 0.03\n";
  const Status setup = load_preset(p, game, back, l);
  EXPECT_FALSE(setup);
  EXPECT_NE(setup.message().find("ball-beam.ball.radius_m"), std::string::npos) << setup.message();
  fs::remove(p);
}

}  // namespace
}  // namespace falconry::app
