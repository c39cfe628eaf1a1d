#include "engine/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <stb_easy_font.h>

namespace falconry::engine {

namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{40, 40, 40};
constexpr Rgb kGrid{225, 225, 225};
constexpr int kTextScale = 2;  // stb_easy_font draws ~7 px glyphs; doubled to read at a glance

class Canvas {
 public:
  Canvas(int w, int h) : image_{w, h, std::vector<std::uint8_t>(3 * std::size_t(w) * h, 255)} {}

  void blend(int x, int y, Rgb c, double alpha = 1.0) {
    if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
    std::uint8_t* p = &image_.rgb[3 * (std::size_t(y) * image_.width + x)];
    for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] + alpha * (c[k] - p[k])));
  }

  void fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = std::max(0, y0); y < std::min(image_.height, y1); ++y) {
      for (int x = std::max(0, x0); x < std::min(image_.width, x1); ++x) blend(x, y, c);
    }
  }

  // a line of the given width: the distance from each pixel to the segment, antialiased
  void line(double x0, double y0, double x1, double y1, Rgb c, double width = 2.0) {
    const double r = 0.5 * width;
    const int xa = int(std::floor(std::min(x0, x1) - r - 1)), xb = int(std::ceil(std::max(x0, x1) + r + 1));
    const int ya = int(std::floor(std::min(y0, y1) - r - 1)), yb = int(std::ceil(std::max(y0, y1) + r + 1));
    const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
    for (int y = ya; y <= yb; ++y) {
      for (int x = xa; x <= xb; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double t = len2 > 0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / len2, 0.0, 1.0) : 0.0;
        const double d = std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
        const double cover = std::clamp(r + 0.5 - d, 0.0, 1.0);
        if (cover > 0) blend(x, y, c, cover);
      }
    }
  }

  void text(int x, int y, const std::string& s, Rgb c) {
    std::vector<char> buf(s.begin(), s.end());
    buf.push_back('\0');
    static thread_local std::vector<char> quads(64 * 1024);
    const int n = stb_easy_font_print(0, 0, buf.data(), nullptr, quads.data(), static_cast<int>(quads.size()));
    const float* v = reinterpret_cast<const float*>(quads.data());
    for (int q = 0; q < n; ++q) {
      // each vertex is x, y, z (floats) and a 4-byte colour: 4 floats
      const float* quad = v + 16 * q;
      const float qx0 = quad[0], qy0 = quad[1], qx1 = quad[8], qy1 = quad[9];
      fill_rect(x + int(qx0 * kTextScale), y + int(qy0 * kTextScale), x + int(qx1 * kTextScale),
                y + int(qy1 * kTextScale), c);
    }
  }

  void mark(double x, double y, PlotSeries::Mark m, double size, Rgb c) {
    const double r = 0.5 * size;
    switch (m) {
      case PlotSeries::Mark::kLine:
        return;
      case PlotSeries::Mark::kDot:
      case PlotSeries::Mark::kRing:
        for (int py = int(std::floor(y - r - 1)); py <= int(std::ceil(y + r + 1)); ++py) {
          for (int px = int(std::floor(x - r - 1)); px <= int(std::ceil(x + r + 1)); ++px) {
            const double d = std::hypot(px + 0.5 - x, py + 0.5 - y);
            const double cover = m == PlotSeries::Mark::kDot ? std::clamp(r + 0.5 - d, 0.0, 1.0)
                                                             : std::clamp(1.25 - std::abs(d - r + 1.0), 0.0, 1.0);
            if (cover > 0) blend(px, py, c, cover);
          }
        }
        return;
      case PlotSeries::Mark::kCross:
        line(x - r, y - r, x + r, y + r, c, 2.5);
        line(x - r, y + r, x + r, y - r, c, 2.5);
        return;
      case PlotSeries::Mark::kDiamond:
        line(x, y - r, x + r, y, c, 3.0);
        line(x + r, y, x, y + r, c, 3.0);
        line(x, y + r, x - r, y, c, 3.0);
        line(x - r, y, x, y - r, c, 3.0);
        return;
    }
  }

  static int text_width(const std::string& s) {
    std::vector<char> buf(s.begin(), s.end());
    buf.push_back('\0');
    return stb_easy_font_width(buf.data()) * kTextScale;
  }

  Image take() { return std::move(image_); }

 private:
  Image image_;
};

// Round tick spacing (1, 2 or 5 times a power of ten) for about `target` ticks.
double tick_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, -int(std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < 0.5 * step ? 0.0 : v);
  return buf;
}

// each tick of an axis: whole multiples of `step` within [lo, hi], at most 64
// (counted, not summed: a step far below lo's precision still ends)
template <class Each>
void for_ticks(double lo, double hi, double step, Each&& each) {
  const double first = std::ceil(lo / step);
  for (int k = 0; k < 64; ++k) {
    const double t = (first + k) * step;
    if (t > hi + 1e-9 * step) break;
    each(t);
  }
}

void draw_panel(Canvas& c, const PlotPanel& panel, int left, int top, int right, int bottom) {
  // on a logarithmic axis everything below is in decades (log10 of the value)
  auto fy = [&](double y) { return !panel.log_y ? y : y > 0.0 ? std::log10(y) : NAN; };
  auto fx = [&](double x) { return !panel.log_x ? x : x > 0.0 ? std::log10(x) : NAN; };
  double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
  for (const PlotSeries& s : panel.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(fx(s.x[i])) || !std::isfinite(fy(s.y[i]))) continue;
      x_min = std::min(x_min, fx(s.x[i]));
      x_max = std::max(x_max, fx(s.x[i]));
      if (s.x[i] < panel.fit_from_x) continue;
      y_min = std::min(y_min, fy(s.y[i]));
      y_max = std::max(y_max, fy(s.y[i]));
    }
  }
  // one x (a sweep of a single delay): the axis around it, so its samples are drawn
  if (x_min == x_max) {
    const double half = panel.log_x ? 0.5 : std::max(1.0, 0.1 * std::abs(x_min));
    x_min -= half, x_max += half;
  }
  if (!(x_min < x_max)) x_min = 0, x_max = 1;
  if (y_min <= y_max && y_max - y_min < panel.min_y_span) {
    const double mid = 0.5 * (y_min + y_max);
    y_min = mid - 0.5 * panel.min_y_span, y_max = mid + 0.5 * panel.min_y_span;
  }
  // a logarithmic axis spans at least a decade: a labelled tick on it, and
  // samples a few percent apart drawn as the near-flat line they are
  if (panel.log_y && y_min <= y_max && y_max - y_min < 1.0) {
    const double mid = 0.5 * (y_min + y_max);
    y_min = mid - 0.5, y_max = mid + 0.5;
  }
  if (!(y_min < y_max)) {
    const double m = std::isfinite(y_min) ? y_min : 0.0;
    y_min = m - 1, y_max = m + 1;
  }
  const double pad = 0.05 * (y_max - y_min);
  // room under the samples for the note's lines
  const double note_lines = panel.note.empty() ? 0.0 : 1.0 + double(std::count(panel.note.begin(), panel.note.end(), '\n'));
  y_min -= pad + 0.07 * note_lines * (y_max - y_min), y_max += pad;
  // marks are drawn whole: room for half of one at each end of the x axis
  bool marks = false;
  for (const PlotSeries& s : panel.series) marks = marks || s.mark != PlotSeries::Mark::kLine;
  if (marks) {
    const double x_pad = 0.04 * (x_max - x_min);
    // and a label's room beside the rightmost
    x_min -= x_pad, x_max += panel.labels.empty() ? x_pad : 3.0 * x_pad;
  }

  // the legend goes beside the title, right-aligned; when both do not fit,
  // it flows from the left in rows of its own under the title
  const int ax0 = left + 80, ax1 = right - 24;  // room for the last tick's label
  int legend_w = 0;
  for (const PlotSeries& s : panel.series)
    if (!s.label.empty()) legend_w += Canvas::text_width(s.label) + 34;
  const bool legend_rows = Canvas::text_width(panel.title) + legend_w + 100 > right - left;
  struct Entry {
    const PlotSeries* series;
    int x, y;
  };
  std::vector<Entry> legend;
  int rows = 0;
  if (legend_rows) {
    int x = ax0;
    rows = 1;
    for (const PlotSeries& s : panel.series) {
      if (s.label.empty()) continue;
      const int w = Canvas::text_width(s.label) + 34;
      if (x + w > ax1 && x > ax0) x = ax0, ++rows;
      legend.push_back({&s, x, top + 6 + 24 * rows});
      x += w;
    }
  } else {
    int x = ax1;
    for (auto it = panel.series.rbegin(); it != panel.series.rend(); ++it) {
      if (it->label.empty()) continue;
      x -= Canvas::text_width(it->label) + 34;
      legend.push_back({&*it, x, top + 6});
    }
  }
  // plot area inside the axes
  const int ay0 = top + 30 + 24 * rows + (rows ? 16 : 0), ay1 = bottom - 48;
  auto X = [&](double x) { return ax0 + (x - x_min) / (x_max - x_min) * (ax1 - ax0); };
  auto Y = [&](double y) { return ay1 - (y - y_min) / (y_max - y_min) * (ay1 - ay0); };

  const double xs = tick_step(x_max - x_min, 8), ys = tick_step(y_max - y_min, 5);
  // a logarithmic axis' grid: 1, 2 and 5 of each decade, each decade
  // labelled (and 2 and 5 when the axis spans under two decades)
  auto log_ticks = [](double lo, double hi, const std::vector<double>& given, auto&& each) {
    if (!given.empty()) {
      for (double v : given) {
        if (!(v > 0.0) || std::log10(v) < lo || std::log10(v) > hi) continue;
        char l[32];
        std::snprintf(l, sizeof l, "%g", v);
        each(std::log10(v), std::string(l));
      }
      return;
    }
    const bool few = hi - lo < 2.0;
    for (int decade = int(std::floor(lo)); decade <= int(std::ceil(hi)); ++decade) {
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = decade + std::log10(m);
        if (t < lo || t > hi) continue;
        char l[32] = "";
        if (m == 1.0 || few) std::snprintf(l, sizeof l, "%g", m * std::pow(10.0, decade));
        each(t, std::string(l));
      }
    }
  };
  if (panel.log_x) {
    log_ticks(x_min, x_max, panel.x_ticks, [&](double t, const std::string& l) {
      c.line(X(t), ay0, X(t), ay1, kGrid, 1.0);
      c.text(int(X(t)) - Canvas::text_width(l) / 2, ay1 + 6, l, kInk);
    });
  } else {
    for_ticks(x_min, x_max, xs, [&](double t) {
      c.line(X(t), ay0, X(t), ay1, kGrid, 1.0);
      const std::string l = tick_label(t, xs);
      c.text(int(X(t)) - Canvas::text_width(l) / 2, ay1 + 6, l, kInk);
    });
  }
  if (panel.log_y) {
    log_ticks(y_min, y_max, panel.y_ticks, [&](double t, const std::string& l) {
      c.line(ax0, Y(t), ax1, Y(t), kGrid, 1.0);
      c.text(ax0 - 8 - Canvas::text_width(l), int(Y(t)) - 6, l, kInk);
    });
  } else {
    for_ticks(y_min, y_max, ys, [&](double t) {
      c.line(ax0, Y(t), ax1, Y(t), kGrid, 1.0);
      const std::string l = tick_label(t, ys);
      c.text(ax0 - 8 - Canvas::text_width(l), int(Y(t)) - 6, l, kInk);
    });
  }
  c.line(ax0, ay0, ax0, ay1, kInk, 1.5);
  c.line(ax0, ay1, ax1, ay1, kInk, 1.5);

  c.text(ax0, top + 6, panel.title, kInk);
  c.text((ax0 + ax1 - Canvas::text_width(panel.x_label)) / 2, ay1 + 26, panel.x_label, kInk);
  c.text(std::max(left + 4, ax0 - 8 - Canvas::text_width(panel.y_label)), ay0 - 22, panel.y_label, kInk);

  for (const Entry& e : legend) {
    const PlotSeries& s = *e.series;
    if (s.mark == PlotSeries::Mark::kLine) c.line(e.x, e.y + 7, e.x + 20, e.y + 7, s.color, 3.0);
    else c.mark(e.x + 10, e.y + 7, s.mark, std::min(s.size, 14.0), s.color);
    c.text(e.x + 24, e.y, s.label, kInk);
  }

  // samples outside the fitted range (before fit_from_x) are drawn at its edge
  bool clipped = false;
  auto clip = [&](double y) {
    const double in = std::clamp(y, y_min, y_max);
    clipped = clipped || in != y;
    return in;
  };
  for (const PlotSeries& s : panel.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.mark != PlotSeries::Mark::kLine) {
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(fx(s.x[i])) && std::isfinite(fy(s.y[i])))
          c.mark(X(fx(s.x[i])), Y(clip(fy(s.y[i]))), s.mark, s.size, s.color);
      continue;
    }
    for (std::size_t i = 1; i < n; ++i) {
      const double a = fy(s.y[i - 1]), b = fy(s.y[i]), xa = fx(s.x[i - 1]), xb = fx(s.x[i]);
      if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(xa) || !std::isfinite(xb)) continue;
      c.line(X(xa), Y(clip(a)), X(xb), Y(clip(b)), s.color, s.width);
    }
  }
  // a label on a white ground, so the marks under it do not hide it
  for (const PlotPanel::Label& l : panel.labels) {
    if (!std::isfinite(fx(l.x)) || !std::isfinite(fy(l.y))) continue;
    const int lx = int(X(fx(l.x))) + 10, ly = int(Y(fy(l.y))) - 16;
    c.fill_rect(lx - 3, ly - 2, lx + Canvas::text_width(l.text) + 3, ly + 16, kWhite);
    c.text(lx, ly, l.text, kInk);
  }
  // the note's lines, the last just above the x axis, on a white ground
  if (!panel.note.empty()) {
    std::vector<std::string> lines;
    for (std::size_t at = 0; at <= panel.note.size();) {
      const std::size_t end = std::min(panel.note.find('\n', at), panel.note.size());
      lines.push_back(panel.note.substr(at, end - at));
      at = end + 1;
    }
    int ly = ay1 - 20 * static_cast<int>(lines.size());
    for (const std::string& line : lines) {
      c.fill_rect(ax0 + 5, ly - 2, ax0 + 11 + Canvas::text_width(line), ly + 18, kWhite);
      c.text(ax0 + 8, ly, line, kInk);
      ly += 20;
    }
  }
  if (clipped) {
    char note[160];
    std::snprintf(note, sizeof note, "drawn clipped for %s < %g", panel.x_label.c_str(), panel.fit_from_x);
    c.text(ax0 + 8, ay0 + 4, note, kInk);
  }
}

}  // namespace

Image render_plot(const std::vector<PlotPanel>& panels, int width, int height) {
  Canvas canvas(width, height);
  canvas.fill_rect(0, 0, width, height, kWhite);
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  for (int i = 0; i < static_cast<int>(panels.size()); ++i) {
    draw_panel(canvas, panels[i], 0, i * height / n, width, (i + 1) * height / n);
  }
  return canvas.take();
}

}  // namespace falconry::engine
