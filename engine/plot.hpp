// Line plots to PNG, drawn on the CPU (no GL, no display): how a headless run
// shows what happened. Panels are stacked top to bottom and may share an x axis.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.hpp"

namespace falconry::engine {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  Rgb color{0, 0, 0};
  double width = 2.0;  // the line's, in pixels
  // a scatter instead of a line: each sample drawn as this mark, `size` pixels across
  enum class Mark { kLine, kDot, kRing, kCross, kDiamond };
  Mark mark = Mark::kLine;
  double size = 10.0;
};

struct PlotPanel {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  // the y axis fits the samples from this x on; a start-up transient before
  // it is drawn clipped to the axis, and the panel says so
  double fit_from_x = -INFINITY;
  // the y axis spans at least this much (in the panel's units): a signal far
  // under what matters (a sub-milli-newton-metre noise) is drawn as the near
  // flat line it is, not stretched over the panel
  double min_y_span = 0.0;
  // logarithmic axes (their samples must be > 0; the others are not drawn)
  bool log_x = false;
  bool log_y = false;
  // text beside a point of the panel (its axes' units), drawn after the series
  struct Label {
    double x = 0.0, y = 0.0;
    std::string text;
  };
  std::vector<Label> labels{};
  // a logarithmic axis' grid and labels at these values instead of its decades (a grid's own rows)
  std::vector<double> x_ticks{}, y_ticks{};
  // a line of text at the plot's bottom left, inside its axes (what a mark means)
  std::string note{};
};

// A fixed palette that reads on white and for common colour blindness (Okabe-Ito).
inline constexpr std::array<Rgb, 6> kPalette = {{
    {0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233},
}};

Image render_plot(const std::vector<PlotPanel>& panels, int width, int height);

}  // namespace falconry::engine
