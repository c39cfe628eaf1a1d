#include "engine/plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace falconry::engine {
namespace {

int count_colour(const Image& img, Rgb c, int x0, int x1, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) n += img.at(x, y) == c;
  }
  return n;
}

TEST(Plot, ASeriesIsDrawnWhereItsValuesAre) {
  // a step: low on the left half, high on the right half
  PlotSeries s{"step", {}, {}, kPalette[1]};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i);
    s.y.push_back(i < 50 ? 0.0 : 10.0);
  }
  const Image img = render_plot({PlotPanel{"t", "x", "y", {s}}}, 400, 300);
  ASSERT_EQ(img.rgb.size(), 400u * 300u * 3u);
  // the plot area spans y from 30 to 252 (top to bottom): the high half of the
  // step lies in the upper part on the right, the low half in the lower part on the left
  const int upper_right = count_colour(img, kPalette[1], 250, 380, 30, 120);
  const int lower_left = count_colour(img, kPalette[1], 90, 220, 160, 252);
  const int upper_left = count_colour(img, kPalette[1], 90, 220, 30, 120);
  EXPECT_GT(upper_right, 100);
  EXPECT_GT(lower_left, 100);
  EXPECT_EQ(upper_left, 0);
}

// a spike at the start (a ramp-in's transient) does not set the scale of a
// panel told to fit what follows it: the small signal after it fills the
// height, and the spike is drawn at the edge
TEST(Plot, APanelFitsTheSamplesAfterItsStartAndClipsTheTransient) {
  PlotSeries s{"after", {}, {}, kPalette[2]};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i);
    s.y.push_back(i < 5 ? 500.0 : (i < 50 ? 0.0 : 1.0));
  }
  PlotPanel fitted{"t", "x", "y", {s}};
  fitted.fit_from_x = 10.0;
  const Image img = render_plot({fitted}, 400, 300);
  // 0 and 1 span the area: the right half's 1 in its upper part, the left's 0 in its lower
  EXPECT_GT(count_colour(img, kPalette[2], 250, 380, 30, 80), 100);
  EXPECT_GT(count_colour(img, kPalette[2], 120, 220, 200, 252), 50);
  // without the fit the step is a line at the bottom
  const Image whole = render_plot({PlotPanel{"t", "x", "y", {s}}}, 400, 300);
  EXPECT_EQ(count_colour(whole, kPalette[2], 250, 380, 30, 200), 0);
  // the spike (x 0 to 5) drawn at the axis' top edge, not above it into the title
  EXPECT_GT(count_colour(img, kPalette[2], 80, 110, 28, 34), 0);
  EXPECT_EQ(count_colour(img, kPalette[2], 80, 110, 0, 27), 0);
}

// a noise far under the panel's narrowest span is drawn near its middle,
// not stretched from top to bottom
TEST(Plot, APanelsNarrowestSpanKeepsANoiseFlat) {
  PlotSeries s{"noise", {}, {}, kPalette[3]};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i);
    s.y.push_back(i % 2 ? 0.3 : -0.3);
  }
  PlotPanel narrow{"t", "x", "y", {s}};
  narrow.min_y_span = 20.0;
  const Image img = render_plot({narrow}, 400, 300);
  // the area is y 30 to 252; 0.6 of a 20-wide axis is 6 px round its middle (141)
  EXPECT_EQ(count_colour(img, kPalette[3], 90, 380, 30, 125), 0);
  EXPECT_EQ(count_colour(img, kPalette[3], 90, 380, 157, 252), 0);
  EXPECT_GT(count_colour(img, kPalette[3], 90, 380, 130, 152), 100);
  // without it, the noise fills the height
  const Image stretched = render_plot({PlotPanel{"t", "x", "y", {s}}}, 400, 300);
  EXPECT_GT(count_colour(stretched, kPalette[3], 90, 380, 30, 60), 0);
}

// a sweep of one point (one delay, 50 ms) is drawn: the axis centres on it
TEST(Plot, ASingleXIsDrawnOnAnAxisAroundIt) {
  for (const bool log_x : {false, true}) {
    PlotSeries s{"one", {50.0}, {3.0}, kPalette[4]};
    s.mark = PlotSeries::Mark::kDot;
    PlotPanel one{"t", "delay", "y", {s}};
    one.log_x = log_x;
    const Image img = render_plot({one}, 400, 300);
    // the dot, at the middle of the plot area (x 80 to 376, y 30 to 252)
    EXPECT_GT(count_colour(img, kPalette[4], 200, 260, 100, 180), 20) << "log_x " << log_x;
  }
}

TEST(Plot, NonFiniteValuesBreakTheLine) {
  PlotSeries s{"gap", {0, 1, NAN, 2, 3}, {0, 0, NAN, 10, 10}, kPalette[0]};
  const Image img = render_plot({PlotPanel{"", "", "", {s}}}, 400, 300);
  // nothing joins (1, 0) to (2, 10): the middle third of the area is empty of the series
  EXPECT_EQ(count_colour(img, kPalette[0], 200, 260, 60, 220), 0);
}

// values far below the ticks' precision (a force limit of 1e-300 N) and far
// above it draw in bounded time: the ticks are counted, not summed
TEST(Plot, TinyAndHugeRangesDrawInBoundedTime) {
  for (double scale : {1e-300, 1e-20, 1e-16, 1e300}) {
    PlotSeries s{"tiny", {0, 1, 2}, {0, 0.5 * scale, scale}, kPalette[0]};
    const Image img = render_plot({PlotPanel{"", "", "", {s}}}, 400, 300);
    EXPECT_GT(count_colour(img, kPalette[0], 0, 400, 0, 300), 0) << scale;
  }
}

TEST(Plot, WritesAPng) {
  const auto path = std::filesystem::temp_directory_path() / "falconry_plot_test.png";
  ASSERT_TRUE(write_png(path, render_plot({PlotPanel{"p", "x", "y", {}}}, 64, 48)));
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::filesystem::remove(path);
  EXPECT_FALSE(write_png("/nonexistent-folder/x.png", render_plot({}, 8, 8)));
}

}  // namespace
}  // namespace falconry::engine
