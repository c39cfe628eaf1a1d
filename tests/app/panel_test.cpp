// The panel's Tune section: what it says of the passivity observer's count.
#include <gtest/gtest.h>

#include "app/panel.hpp"

namespace falconry::app {
namespace {

engine::HapticSnapshot at(double t_s, double in_J, double stored_J) {
  engine::HapticSnapshot s;
  s.t_s = t_s;
  s.energy_J = in_J;
  s.stored_energy_J = stored_J;
  s.ramp = 1.0;  // the force in full: no fault, no ramp
  return s;
}

TEST(PanelEnergy, ASpringGivingBackWhatItStoredIsNoGeneration) {
  PlotHistory h;
  // pushed into a wall (the count rises, the spring holds it), then let out
  // (the count falls with what the spring held): nothing was made
  for (int i = 0; i <= 100; ++i) h.add(at(0.01 * i, 0.05 * i / 100.0 + 0.001 * i / 100.0, 0.05 * i / 100.0));
  for (int i = 100; i >= 0; --i) h.add(at(2.0 - 0.01 * i, 0.05 * i / 100.0 + 0.001, 0.05 * i / 100.0));
  const EnergyTrend e = energy_trend(h);
  EXPECT_LT(e.generated_J, 1e-6);
  EXPECT_NEAR(e.seconds, 2.0, 1e-3);
}

TEST(PanelEnergy, AFallOfWhatWasDissipatedIsWhatTheRenderingGenerated) {
  PlotHistory h;
  for (int i = 0; i < 50; ++i) h.add(at(0.01 * i, 0.002 * i, 0.0));  // dissipating, up to 98 mJ
  for (int i = 0; i < 50; ++i) h.add(at(0.5 + 0.01 * i, 0.098 - 0.0005 * i, 0.0));  // then giving 24.5 mJ back
  const EnergyTrend e = energy_trend(h);
  EXPECT_NEAR(e.generated_J, 0.0245, 1e-5);
  EXPECT_GT(e.generated_J, engine::kGeneratingMuch_J) << "the panel calls it GENERATING";
}

TEST(PanelEnergy, AFallWhileTheForceRampsInAfterAStallIsLeftOutAndCounted) {
  PlotHistory h;
  for (int i = 0; i < 50; ++i) h.add(at(0.01 * i, 0.002 * i, 0.0));  // dissipating, up to 98 mJ
  for (int i = 0; i < 30; ++i) {  // a stall: the ramp-in at depth makes 30 mJ
    engine::HapticSnapshot s = at(0.5 + 0.01 * i, 0.098 - 0.001 * i, 0.0);
    s.faults = engine::kFaultLoopStall;
    s.ramp = i / 30.0;
    h.add(s);
  }
  for (int i = 0; i < 20; ++i) h.add(at(0.8 + 0.01 * i, 0.069 - 0.0001 * i, 0.0));  // then 1.9 mJ generated
  const EnergyTrend e = energy_trend(h);
  EXPECT_NEAR(e.generated_J, 0.0019, 1e-5) << "only what came after the ramp";
  EXPECT_EQ(e.disturbances, 1);
  // the force at its limit is part of a buzz, not a disturbance of it
  engine::HapticSnapshot limited = at(1.0, 0.0, 0.0);
  limited.faults = engine::kFaultLimited;
  limited.ramp = 1.0;
  EXPECT_FALSE(engine::energy_disturbed(limited));
}

TEST(PanelEnergy, OnlyTheHistoryShownCounts) {
  PlotHistory h;
  h.add(at(0.0, 1.0, 0.0));
  h.add(at(0.01, 0.5, 0.0));  // half a joule generated, long ago
  for (int i = 0; i < PlotHistory::kHistory; ++i) h.add(at(0.02 + 0.01 * i, 0.5 + 1e-5 * i, 0.0));
  EXPECT_EQ(energy_trend(h).generated_J, 0.0);
}

}  // namespace
}  // namespace falconry::app
