// The guided wall demo: what it calls a buzz and a quiet try, its steps and
// the gains each asks for, the file a class compares, and the closed loop it
// judges (the emulated Falcon held by the mouse's firm hand).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/guided_wall.hpp"
#include "engine/passivity_observer.hpp"
#include "engine/snapshot.hpp"
#include "scenes/wall/wall_scene.hpp"
#include "tests/support/session.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;

// `seconds` of touching at K, B, 100 frames a second, the count falling by `fall_J_s` a second
double touch(GuidedWall& g, double t0, double seconds, double K, double B, double start_J, double fall_J_s,
             bool controller = false) {
  double t = t0;
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i, t = t0 + 0.01 * i)
    g.observe({t, true, start_J - fall_J_s * (t - t0), K, B, controller});
  return t;
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

TEST(GuidedWall, AKeptUpFallIsABuzzAndOneJoltIsNot) {
  GuidedWall g("a", falconry::testing::temp("guided_unused.csv"));
  // 2 mJ a second for 2 s: each half second falls, 3 of them together by 3 mJ
  double t = touch(g, 0.0, 2.0, 9000, 0, 0.5, 2e-3);
  ASSERT_TRUE(g.current());
  EXPECT_TRUE(g.current()->buzzed()) << g.current()->buzz_J;
  // a fast push: 20 mJ within a tenth of a second, then at rest
  GuidedWall j("a", falconry::testing::temp("guided_unused.csv"));
  t = touch(j, 0.0, 0.1, 2000, 2, 0.5, 0.2);
  t = touch(j, t + 0.01, 2.0, 2000, 2, 0.48, 0.0);
  ASSERT_TRUE(j.current());
  EXPECT_GT(j.current()->generated_J, engine::kGeneratingMuch_J) << "the panel's word says it generated";
  EXPECT_FALSE(j.current()->buzzed()) << "but it did not keep generating";
  EXPECT_TRUE(j.current()->quiet());
  // a slow fall of a ringing a hand does not feel: 0.1 mJ a second
  GuidedWall s("a", falconry::testing::temp("guided_unused.csv"));
  touch(s, 0.0, 3.0, 7000, 0, 0.5, 1e-4);
  EXPECT_FALSE(s.current()->buzzed());
}

// a stall of the loop: the force ramps in again at depth, and the count falls with no gain to blame
TEST(GuidedWall, AFaultOrAStallEndsATryAsDisturbedAndItIsNotJudged) {
  GuidedWall g("a", falconry::testing::temp("guided_unused.csv"));
  g.next();  // the stiffen step
  double t = touch(g, 0.0, 1.0, 2000, 0, 0.5, 0.0);
  for (int i = 0; i < 50; ++i, t += 0.01) {  // half a second of ramp-in, the count falling 4 mJ a second
    GuidedFrame f{t, true, 0.5 - 4e-3 * 0.01 * i, 2000, 0, false};
    f.disturbed = true;
    f.fault_count = 1;
    g.observe(f);
  }
  ASSERT_EQ(g.tries().size(), 1u);
  EXPECT_TRUE(g.tries()[0].disturbed);
  EXPECT_FALSE(g.tries()[0].judged());
  EXPECT_STREQ(g.tries()[0].verdict(), "disturbed");
  EXPECT_FALSE(g.current()) << "no try while the force ramps in";
  // back in full: after half a second to settle, a new try, which a fault between two frames (its count grew) ends
  GuidedFrame f{t, true, 0.4, 2000, 0, false};
  f.fault_count = 1;
  g.observe(f);
  EXPECT_FALSE(g.current()) << "the tool is still thrown about by the ramp-in";
  f.t_s = t + kGuidedSettle_s + 0.01;
  g.observe(f);
  ASSERT_TRUE(g.current());
  f.t_s += 0.01;
  f.fault_count = 2;
  g.observe(f);
  EXPECT_FALSE(g.current());
  EXPECT_EQ(g.disturbed_tries(), 1u) << "the second touched under a tenth of a second: a brush, not kept";
  EXPECT_EQ(g.buzz_K_N_m(), 0.0) << "no buzz was found in what the stall made";
  // a try that buzzed and then was disturbed is not the step's buzz either
  g.observe({f.t_s + 0.1, false, 0.4, 3000, 0, false});  // (its fault count back at 0 is one more change: settled by 1 s)
  t = touch(g, f.t_s + 1.0, 2.0, 3000, 0, 0.4, 3e-3);
  ASSERT_TRUE(g.current());
  ASSERT_GT(g.current()->buzz_J, kGuidedBuzz_J);
  EXPECT_EQ(g.buzz_K_N_m(), 3000.0) << "under way, it buzzed";
  GuidedFrame stall{t + 0.01, true, 0.39, 3000, 0, false};
  stall.fault_count = 3;
  g.observe(stall);
  EXPECT_TRUE(g.tries().back().disturbed);
  EXPECT_FALSE(g.tries().back().buzzed());
  EXPECT_EQ(g.buzz_K_N_m(), 0.0) << "a disturbed try is not judged, its buzz neither";
}

// a buzz clipped at the force limit does not show: such a try is not judged
TEST(GuidedWall, ATryAtTheForceLimitIsNotJudged) {
  GuidedWall g("a", falconry::testing::temp("guided_unused.csv"));
  double t = 0.0;
  for (int i = 0; i <= 300; ++i, t = 0.01 * i) {
    GuidedFrame f{t, true, 0.5 - 3e-3 * t, 12000, 0, false};
    f.limited = i % 2 == 0;  // half its ticks at the limit
    g.observe(f);
  }
  ASSERT_TRUE(g.current());
  EXPECT_TRUE(g.current()->at_limit());
  EXPECT_FALSE(g.current()->judged());
  EXPECT_FALSE(g.current()->buzzed());
  EXPECT_FALSE(g.current()->quiet());
  EXPECT_STREQ(g.current()->verdict(), "at the force limit");
}

TEST(GuidedWall, StepsFindTheBuzzTheDampingAndTheControllerAndAskForTheirGains) {
  const fs::path csv = falconry::testing::temp("guided_steps.csv");
  fs::remove(csv);
  GuidedWall g("Ada", csv);
  EXPECT_EQ(g.step(), GuidedStep::kTouch);
  EXPECT_FALSE(g.step_done());
  double t = touch(g, 0.0, 1.6, 2000, 2, 0.1, 0.0);
  EXPECT_TRUE(g.step_done());
  g.next();
  ASSERT_EQ(g.step(), GuidedStep::kStiffen);
  const auto zero_b = g.take_request();
  ASSERT_TRUE(zero_b);
  EXPECT_EQ(zero_b->K_N_m, 2000.0);
  EXPECT_EQ(zero_b->B_N_s_m, 0.0) << "the stiffen step starts without damping";
  EXPECT_FALSE(g.take_request()) << "asked once";
  t = touch(g, t + 0.01, 2.0, 4000, 0, 0.1, 0.0);  // quiet
  EXPECT_FALSE(g.step_done());
  t = touch(g, t + 0.01, 2.0, 11000, 0, 0.1, 3e-3);  // buzzes
  EXPECT_TRUE(g.step_done());
  EXPECT_EQ(g.buzz_K_N_m(), 11000.0);
  g.next();
  ASSERT_EQ(g.step(), GuidedStep::kDamp);
  const auto at_buzz = g.take_request();
  ASSERT_TRUE(at_buzz);
  EXPECT_EQ(at_buzz->K_N_m, 11000.0);
  EXPECT_EQ(at_buzz->B_N_s_m, 0.0);
  t = touch(g, t + 0.01, 3.1, 11000, 0, 0.1, 0.0);  // quiet at B = 0 (a hand that held it this time): no damping added
  EXPECT_FALSE(g.step_done());
  t = touch(g, t + 0.01, 2.0, 11000, 2, 0.1, 3e-3);  // still buzzing
  EXPECT_FALSE(g.step_done());
  // quiet for its first 1.6 s, then buzzing: never taken for quiet
  t = touch(g, t + 0.01, 1.6, 11000, 4, 0.1, 0.0);
  EXPECT_FALSE(g.step_done()) << "under way, it has not been quiet long enough";
  t = touch(g, t + 0.01, 2.0, 11000, 4, 0.1, 3e-3);
  EXPECT_FALSE(g.step_done());
  t = touch(g, t + 0.01, 3.1, 5000, 6, 0.1, 0.0);  // quiet, but at a lower K: not what the step asks
  EXPECT_FALSE(g.step_done());
  t = touch(g, t + 0.01, 3.1, 11000, 8, 0.1, 0.0);
  EXPECT_TRUE(g.step_done());
  EXPECT_EQ(g.quiet_B_N_s_m(), 8.0);
  g.next();
  ASSERT_EQ(g.step(), GuidedStep::kControl);
  const auto fresh = g.take_request();
  ASSERT_TRUE(fresh);
  EXPECT_TRUE(fresh->restart_count) << "the controller pays back only what is generated from here";
  EXPECT_FALSE(at_buzz->restart_count);
  t = touch(g, t + 0.01, 3.1, 11000, 0, 0.1, 0.0, false);  // quiet without the controller does not count
  EXPECT_FALSE(g.step_done());
  t = touch(g, t + 0.01, 2.0, 11000, 0, 0.1, 3e-3, true);  // the controller on, still buzzing
  EXPECT_FALSE(g.step_done());
  EXPECT_TRUE(g.controller_tried());
  EXPECT_FALSE(g.controller_held());
  // the same try goes on: the controller's damping quiets it, and 3 s without a buzz make it quiet
  t = touch(g, t + 0.01, 2.0, 11000, 0, 0.094, 0.0, true);
  EXPECT_FALSE(g.step_done()) << "not yet 3 s without a buzz";
  t = touch(g, t + 0.01, 1.2, 11000, 0, 0.094, 0.0, true);
  EXPECT_TRUE(g.step_done());
  g.next();
  EXPECT_EQ(g.step(), GuidedStep::kCompare);
  EXPECT_NE(g.text().find("K = 11000"), std::string::npos) << g.text();
  EXPECT_NE(g.text().find("B = 8.00"), std::string::npos) << g.text();
  EXPECT_NE(g.text().find("held it"), std::string::npos) << g.text();
  ASSERT_TRUE(g.finish());
  // a row per try, each with the student's name and its verdict
  const std::vector<std::string> rows = lines(csv);
  ASSERT_EQ(rows.size(), 1u + 10u);
  EXPECT_EQ(rows[0].rfind("who,started_utc,try,step,", 0), 0u);
  EXPECT_EQ(rows[1].rfind("Ada,", 0), 0u);
  EXPECT_NE(rows[3].find(",stiffen,"), std::string::npos) << rows[3];
  EXPECT_NE(rows[3].find(",buzzed"), std::string::npos) << rows[3];
  EXPECT_NE(rows[10].find(",control,"), std::string::npos) << rows[10];
  EXPECT_NE(rows[10].find(",buzzed then quiet"), std::string::npos) << rows[10];
  fs::remove(csv);
}

TEST(GuidedWall, TriesAreAppendedForAClassAndNothingIsLostWhenTheFileCannotBeWritten) {
  const fs::path dir = falconry::testing::temp("guided_class");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path csv = dir / "guided_wall.csv";
  for (const char* who : {"Ada", "Bo, the second"}) {
    GuidedWall g(who, csv);
    touch(g, 0.0, 1.6, 2000, 2, 0.1, 0.0);
    ASSERT_TRUE(g.finish());
    EXPECT_EQ(g.written(), 1u);
  }
  std::vector<std::string> rows = lines(csv);
  ASSERT_EQ(rows.size(), 3u) << "one header, a row each";
  EXPECT_EQ(rows[2].rfind("Bo  the second,", 0), 0u) << "a comma in a name does not split the row: " << rows[2];
  // a file of another layout is left alone: the tries go beside it
  std::ofstream(dir / "other.csv") << "x,y\n1,2\n";
  GuidedWall other("Cy", dir / "other.csv");
  touch(other, 0.0, 1.6, 2000, 2, 0.1, 0.0);
  ASSERT_TRUE(other.finish());
  EXPECT_EQ(other.csv(), dir / "other_2.csv");
  EXPECT_EQ(lines(dir / "other.csv").size(), 2u);
  // a folder that cannot be written: said, and the tries wait
  GuidedWall lost("Di", dir / "no" / "such" / "folder.csv");
  touch(lost, 0.0, 1.6, 2000, 2, 0.1, 0.0);
  const Status r = lost.finish();
  EXPECT_FALSE(r);
  EXPECT_NE(r.message().find("1 try of the guided demo waits"), std::string::npos) << r.message();
  EXPECT_EQ(lost.unwritten(), 1u);
  EXPECT_EQ(lost.unwritten_rows().rfind("Di,", 0), 0u) << "what a caller shows when it cannot write them";
  fs::create_directories(dir / "no" / "such");
  EXPECT_TRUE(lost.flush());
  EXPECT_EQ(lost.unwritten(), 0u);
  // a brush of the wall is no try
  GuidedWall brush("Ed", dir / "brush.csv");
  touch(brush, 0.0, 0.05, 2000, 2, 0.1, 0.0);
  brush.observe({0.1, false, 0.1, 3000, 2, false});
  EXPECT_TRUE(brush.tries().empty());
  fs::remove_all(dir);
}

// The closed loop, as the window runs it: the emulated Falcon held into the
// wall by the mouse's firm hand, at 1 kHz. At the top of the wall's range it
// rings and the guide calls it a buzz; inside the firm hand's Z-width (up to
// 6400 N/m at B = 0, falconry demo zwidth --hand firm) and at the wall's
// defaults it is quiet. (The passivity controller does not quiet the top of
// the range: measured, 0.79 mJ in a buzz with it against 0.58 without. The
// buzz swings in a few samples, and a damper computed from the last step's
// motion, acting a period late on the emulated Falcon's, pushes with it as
// often as against it. The guide says so rather than promise it.)
TEST(GuidedWall, TheEmulatedFalconHeldFirmlyBuzzesAtTheTopOfTheRangeAndNotInsideItsZWidth) {
  struct Case {
    double K, B;
    bool buzz;
    bool controller = false;
  };
  for (const Case c : {Case{12000, 0, true}, Case{6000, 0, false}, Case{2000, 2, false}}) {
    SessionOptions o = falconry::testing::simulated();
    o.hand = devices::firm_hand();
    // 9 mm into the wall, where the mouse's aim holds it
    o.script = [](double) { return devices::HandPose(Vec3(-0.029, 0, 0), Eigen::Quaterniond::Identity()); };
    o.adjust_settings = [&](scenes::SceneSettings& s) {
      s.set(*s.find("stiffness_N_m"), c.K);
      s.set(*s.find("damping_N_s_m"), c.B);
    };
    o.duration = from_seconds(5.0);
    o.keep_every = 2;
    o.write_csv = false;
    Session session(o);
    session.set_passivity_controller(c.controller);
    std::string error;
    ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
    ASSERT_TRUE(session.run_to_end(error)) << error;
    GuidedWall g("test", falconry::testing::temp("guided_loop.csv"));
    double last = 0.0;
    for (const engine::HapticSnapshot& s : session.kept())
      if (s.t_s > 1.0) {  // after the ramp-in and the first contact
        g.observe(guided_frame(s));
        last = s.t_s;
      }
    ASSERT_GE(last, 4.9);
    ASSERT_TRUE(g.current()) << "the tool touched the wall";
    EXPECT_GT(g.current()->touched_s, 3.5);
    EXPECT_EQ(g.current()->buzzed(), c.buzz) << "K " << c.K << " B " << c.B << " controller " << c.controller << ": "
                                             << 1e3 * g.current()->buzz_J << " mJ in a buzz of "
                                             << 1e3 * g.current()->generated_J << " made";
    EXPECT_EQ(g.current()->quiet(), !c.buzz) << "K " << c.K << " B " << c.B << " controller " << c.controller;
  }
}

}  // namespace
}  // namespace falconry::app
