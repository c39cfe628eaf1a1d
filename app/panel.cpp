#include "app/panel.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include <imgui.h>

#include "app/presets.hpp"
#include "devices/haptic_device.hpp"
#include "engine/passivity_observer.hpp"
#include "scenes/wall/wall_scene.hpp"
#include "scenes/registry.hpp"
#include "scenes/teleop/teleop_scene.hpp"

namespace falconry::app {

namespace {

// the narrowest span a live plot draws: 50 mN and 5 mN m, about what a hand
// feels; a signal at rest stays the flat line it is
constexpr float kPlotMinForceSpan_N = 0.05f;
constexpr float kPlotMinTorqueSpan_Nm = 0.005f;

void remember(PanelState& st, const std::string& name) {
  if (!st.map_widgets) return;
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  st.widgets[name] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

bool combo(const char* label, std::string& value, const std::vector<std::string>& options) {
  bool changed = false;
  if (ImGui::BeginCombo(label, value.c_str())) {
    for (const std::string& o : options)
      if (ImGui::Selectable(o.c_str(), o == value)) {
        value = o;
        changed = true;
      }
    ImGui::EndCombo();
  }
  return changed;
}

// A parameter of a table: a slider to drag and a field for the exact number
// (Enter), or a list for a named choice; a reset to `start` (the value the
// scene or the run started with); its bounds and origin in the tooltip.
bool gain(PanelState& st, const ParamSpec& p, double& value, double start) {
  ImGui::PushID(p.key.c_str());
  bool changed = false;
  // the name and unit in full, on a line of their own (wrapped in a narrow panel)
  ImGui::TextWrapped("%s", p.titled().c_str());
  const bool label_hovered = ImGui::IsItemHovered();
  const float avail = ImGui::GetContentRegionAvail().x;
  if (p.is_choice()) {
    ImGui::SetNextItemWidth(0.78f * avail + ImGui::GetStyle().ItemSpacing.x);
    int index = static_cast<int>(p.clamp(value));
    if (ImGui::BeginCombo("##choice", p.choices[static_cast<std::size_t>(index)].c_str())) {
      for (std::size_t i = 0; i < p.choices.size(); ++i)
        if (ImGui::Selectable(p.choices[i].c_str(), static_cast<int>(i) == index)) {
          value = static_cast<double>(i);
          changed = true;
        }
      ImGui::EndCombo();
    }
  } else {
    ImGui::SetNextItemWidth(0.5f * avail);
    const double min = p.min, max = p.max;
    changed |= ImGui::SliderScalar("##drag", ImGuiDataType_Double, &value, &min, &max, "%.4g",
                                   ImGuiSliderFlags_AlwaysClamp);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(0.28f * avail);
    double exact = value;
    if (ImGui::InputDouble("##exact", &exact, 0.0, 0.0, "%.6g", ImGuiInputTextFlags_EnterReturnsTrue)) {
      value = p.clamp(exact);
      changed = true;
      // a refused value is said, not swallowed
      if (value != exact) {
        char why[200];
        std::snprintf(why, sizeof why, "%s: %.6g is outside %.6g to %.6g; set to %.6g", p.key.c_str(), exact, p.min,
                      p.max, value);
        st.message = why;
      }
    }
  }
  remember(st, "param." + p.key);
  ImGui::SameLine();
  if (ImGui::SmallButton("reset")) {
    value = start;
    changed = true;
  }
  if (label_hovered || ImGui::IsItemHovered()) {
    // wrapped: an origin's note runs to a few sentences
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 32.0f);
    ImGui::Text("%s\nfrom %.6g to %.6g; started at %.6g\n%s%s%s", p.key.c_str(), p.min, p.max, start,
                p.origin == Origin::seed ? "seed" : "chosen", p.note.empty() ? "" : ": ", p.note.c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
  ImGui::PopID();
  return changed;
}

// a plot's vertical range: its samples' own, but never narrower than
// `min_span` (a signal at rest is drawn as the flat line it is, not its
// micro-newton noise stretched over the plot)
std::pair<float, float> plot_range(const std::vector<float>& v, float min_span) {
  if (v.empty()) return {-0.5f * min_span, 0.5f * min_span};
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const float mid = 0.5f * (*lo + *hi), half = 0.5f * std::max(*hi - *lo, min_span);
  return {mid - half, mid + half};
}

void plot_line(const std::string& id, const std::vector<float>& v, const char* overlay, float min_span, float height) {
  const auto [lo, hi] = plot_range(v, min_span);
  ImGui::PlotLines(("##" + id).c_str(), v.data(), static_cast<int>(v.size()), 0, overlay, lo, hi,
                   ImVec2(ImGui::GetContentRegionAvail().x, height));
}

void plot(const char* label, const PlotHistory& h, const std::array<PlotHistory::Series, 3>& s, const char* unit,
          float min_span) {
  static const char* axis[3] = {"x", "y", "z"};
  std::vector<float> v;
  for (int k = 0; k < 3; ++k) {
    h.ordered(s[static_cast<std::size_t>(k)], v);
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "%s %s %.3f %s", label, axis[k], v.empty() ? 0.0f : v.back(), unit);
    plot_line(std::string(label) + axis[k], v, overlay, min_span, 38);
  }
}

// position (x) against force (x): the wall's force law, as points
void scatter(const PlotHistory& h) {
  std::vector<float> x, f;
  h.ordered(h.position[0], x);
  h.ordered(h.force[0], f);
  const ImVec2 size(ImGui::GetContentRegionAvail().x, 110);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(30, 30, 36, 255));
  ImGui::Dummy(size);
  if (x.empty()) return;
  const auto [xmin, xmax] = std::minmax_element(x.begin(), x.end());
  const auto [fmin, fmax] = std::minmax_element(f.begin(), f.end());
  const float xr = std::max(*xmax - *xmin, 1e-4f), fr = std::max(*fmax - *fmin, 0.1f);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const float px = p0.x + 4 + (size.x - 8) * (x[i] - *xmin) / xr;
    const float py = p0.y + size.y - 4 - (size.y - 8) * (f[i] - *fmin) / fr;
    dl->AddCircleFilled(ImVec2(px, py), 1.5f, IM_COL32(240, 120, 200, 255));
  }
  char label[96];
  std::snprintf(label, sizeof label, "x %.1f..%.1f mm, fx %.2f..%.2f N", 1e3f * *xmin, 1e3f * *xmax, *fmin, *fmax);
  dl->AddText(ImVec2(p0.x + 4, p0.y + 2), IM_COL32(200, 200, 200, 255), label);
}

double us(Nanos d) { return 1e-3 * static_cast<double>(d.count()); }

// a tick label: 100, 1k, 10k
std::string short_number(double v) {
  char t[16];
  if (v >= 1000.0) std::snprintf(t, sizeof t, "%gk", v / 1000.0);
  else std::snprintf(t, sizeof t, "%g", v);
  return t;
}

// The wall's (K, B) in effect on the device's Z-width map: the measured
// points (stable filled, unstable crossed), Colgate and Schenkel's line for the
// map's b, and the point in effect as a diamond; without a map, the line for
// the panel's assumed b alone. Hovering says what was measured nearest.
void draw_zwidth_map(PanelState& st, const Session& session, const engine::PassivityCheck& pc) {
  if (!st.map_read) {
    st.map_read = true;
    st.map_error.clear();
    st.have_map = !st.map_folder.empty() && read_zwidth_map(st.map_folder, st.zwidth_map, st.map_error);
  }
  const ZWidthMap* map = st.have_map ? &st.zwidth_map : nullptr;
  const double K = pc.stiffness_N_m, B = pc.damping_N_s_m;
  // the axes: the map's grid (or the demo's), reaching the point in effect
  double k_lo = INFINITY, k_hi = 0.0, b_hi = 0.0;
  if (map) {
    for (const ZWidthMap::Point& p : map->points)
      k_lo = std::min(k_lo, p.K_N_m), k_hi = std::max(k_hi, p.K_N_m), b_hi = std::max(b_hi, p.B_N_s_m);
  } else {
    const ZWidthGrid g = default_zwidth_grid();
    k_lo = g.stiffness_N_m.front(), k_hi = g.stiffness_N_m.back(), b_hi = g.damping_N_s_m.back();
  }
  if (K > 0.0) k_lo = std::min(k_lo, K), k_hi = std::max(k_hi, K);
  k_lo /= 1.25, k_hi *= 1.25;
  b_hi = std::max({b_hi, B, 1.0}) * 1.06;
  const double b = map ? map->bound_damping_N_s_m() : pc.physical_damping_N_s_m;
  const double T = map ? 1.0 / map->rate_Hz : pc.period_s;

  const float w = ImGui::GetContentRegionAvail().x, h = 170.0f;
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("zwidth_map", ImVec2(w, h));
  remember(st, "tune.map");
  const bool hovered = ImGui::IsItemHovered();
  const float x0 = o.x + 40.0f, x1 = o.x + w - 6.0f, y0 = o.y + 4.0f, y1 = o.y + h - 18.0f;
  auto X = [&](double v) { return x0 + (x1 - x0) * static_cast<float>(v / b_hi); };
  auto Y = [&](double v) { return y1 - (y1 - y0) * static_cast<float>(std::log(v / k_lo) / std::log(k_hi / k_lo)); };
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 grid = IM_COL32(90, 90, 100, 120), text = ImGui::GetColorU32(ImGuiCol_TextDisabled);
  dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), ImGui::GetColorU32(ImGuiCol_FrameBg));
  for (double k = std::pow(10.0, std::ceil(std::log10(k_lo))); k < k_hi; k *= 10.0) {
    dl->AddLine(ImVec2(x0, Y(k)), ImVec2(x1, Y(k)), grid);
    const std::string label = short_number(k);
    dl->AddText(ImVec2(o.x + 2.0f, Y(k) - 7.0f), text, label.c_str());
  }
  // about five ticks, at 1, 2 or 5 times a power of ten
  const double raw = b_hi / 5.0, decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double b_tick = decade * (raw / decade >= 5.0 ? 5.0 : raw / decade >= 2.0 ? 2.0 : 1.0);
  for (double v = 0.0; v < b_hi; v += b_tick) {
    dl->AddLine(ImVec2(X(v), y0), ImVec2(X(v), y1), grid);
    const std::string label = short_number(v);
    dl->AddText(ImVec2(X(v) - 3.0f, y1 + 2.0f), text, label.c_str());
  }
  if (map)
    for (const ZWidthMap::Point& p : map->points) {
      const ImVec2 c(X(p.B_N_s_m), Y(p.K_N_m));
      if (p.stable) dl->AddCircleFilled(c, 2.5f, IM_COL32(80, 200, 90, 255));
      else {
        const ImU32 red = IM_COL32(230, 70, 60, 255);
        dl->AddLine(ImVec2(c.x - 2.5f, c.y - 2.5f), ImVec2(c.x + 2.5f, c.y + 2.5f), red);
        dl->AddLine(ImVec2(c.x - 2.5f, c.y + 2.5f), ImVec2(c.x + 2.5f, c.y - 2.5f), red);
      }
    }
  // Colgate and Schenkel's K for each B, from B = 0 to where it leaves the axes
  std::vector<ImVec2> line;
  for (int i = 0; i <= 100; ++i) {
    const double bb = std::min(b, b_hi) * i / 100.0, k = engine::passive_stiffness_N_m(b, bb, T);
    if (k < k_lo) break;
    if (k <= k_hi) line.emplace_back(X(bb), Y(k));
  }
  dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(90, 150, 240, 255), ImDrawFlags_None, 2.0f);
  // the gains in effect (K = 0 on the axis' foot)
  const ImVec2 c(X(B), K > 0.0 ? Y(K) : y1);
  const float r = 6.0f;
  const ImVec2 diamond[4] = {{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}};
  dl->AddConvexPolyFilled(diamond, 4, IM_COL32(250, 210, 60, 255));
  dl->AddPolyline(diamond, 4, IM_COL32(20, 20, 20, 255), ImDrawFlags_Closed, 1.5f);
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const double mb = b_hi * (m.x - x0) / (x1 - x0), mk = k_lo * std::pow(k_hi / k_lo, (y1 - m.y) / (y1 - y0));
    const ZWidthMap::Point* p = map ? map->nearest(mk, mb) : nullptr;
    if (p)
      ImGui::SetTooltip("measured at K %.0f N/m, B %.2f N s/m: %s%s", p->K_N_m, p->B_N_s_m,
                        p->stable ? "stable" : "unstable", p->passive ? "" : ", the wall generated energy");
    else
      ImGui::SetTooltip("K %.0f N/m, B %.2f N s/m: %s", mk, mb,
                        engine::passive_stiffness_N_m(b, mb, T) > mk ? "inside the passivity line"
                                                                     : "outside the passivity line");
  }

  // what it shows, in words
  ImGui::PushTextWrapPos(0.0f);
  if (map) {
    ImGui::TextDisabled("K [N/m] up, B [N s/m] across; dots stable, crosses unstable, measured on %s, %s, at %.0f "
                        "Hz; the line: b > KT/2 + |B| with b = %.2f N s/m (the map's device and hand)",
                        map->device.c_str(), map->hand == "none" ? "no hand" : (map->hand + " hand").c_str(),
                        map->rate_Hz, b);
    if (!map->complete)
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1), "part of the grid only: the sweep that made it was stopped early");
    if (map->device != session.device_name() || map->rate_Hz != session.rate_hz())
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1), "not this run's device and rate (%s at %.0f Hz)",
                         session.device_name().c_str(), session.rate_hz());
    if (const ZWidthMap::Point* p = map->nearest(K, B))
      ImGui::TextColored(p->stable ? ImVec4(0.5f, 0.9f, 0.5f, 1) : ImVec4(1.0f, 0.4f, 0.3f, 1),
                         "K %.0f, B %.2f: the nearest measured (K %.0f, B %.2f) was %s", K, B, p->K_N_m, p->B_N_s_m,
                         p->stable ? "stable" : "unstable: expect a buzz");
    else
      ImGui::Text("K %.0f, B %.2f: beyond what the map measured", K, B);
  } else {
    ImGui::TextDisabled("K [N/m] up, B [N s/m] across; the line: b > KT/2 + |B| for b = %.1f N s/m (%s) at %.0f Hz",
                        b, session.hand_damping().whose, 1.0 / T);
    if (!st.map_error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1), "%s", st.map_error.c_str());
    else if (!st.map_folder.empty()) {
      const bool emulated = session.device_name().rfind("emulated", 0) == 0;
      ImGui::TextDisabled("no Z-width map in %s: `falconry demo zwidth --device %s --hand %s --out %s` measures "
                          "one%s",
                          st.map_folder.string().c_str(), session.device_name().c_str(), emulated ? "firm" : "none",
                          st.map_folder.string().c_str(),
                          emulated ? " (the mouse's hand is the firm one), in a second" : ", with the grip let go");
    }
  }
  ImGui::PopTextWrapPos();
  if (!st.map_folder.empty() && ImGui::SmallButton("read the map again")) st.map_read = false;
}

// what a write of the guide's tries said: a failure once in the message line
void guide_wrote(PanelState& st, const Status& r) {
  if (!r && r.message() != st.guide_error) st.message = r.message();
  st.guide_error = r ? "" : r.message();
}

// Ends the guided demo: its last try closed and every try written, counted
// for the exit's line, and the guide gone. A failed write keeps it open (its
// tries wait for the next attempt) and is returned.
Status end_guide(PanelState& st) {
  if (!st.guide) return Status::ok();
  const Status r = st.guide->finish();
  if (!r) return r;
  st.guide_written += st.guide->written();
  st.guide_csv = st.guide->csv();
  st.guide.reset();
  st.guide_flushed_at = 0;
  return r;
}

// The guided wall demo: its step, its text, next (highlighted once the step
// is done), back and end, the student's name, and the try in progress.
void draw_guide(PanelState& st, Session& session, const engine::HapticSnapshot& s) {
  if (!st.guide) {
    if (ImGui::Button("guided demo")) {
      st.guide.emplace(st.guide_who, st.map_folder / kGuidedCsv);
      st.guide_started_params = session.published_params();  // "end" puts them back
      st.guide_started_controller = session.passivity_controller();
    }
    remember(st, "tune.guide");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("steps through raising K until the wall buzzes, damping it, and the passivity controller;\n"
                        "every try is kept in %s", (st.map_folder / kGuidedCsv).string().c_str());
    return;
  }
  GuidedWall& g = *st.guide;
  g.observe(guided_frame(s));
  if (const std::optional<GuidedGains> r = g.take_request()) {
    scenes::ParamValues v = session.published_params();
    v[scenes::kWallStiffness] = r->K_N_m;
    v[scenes::kWallDamping] = r->B_N_s_m;
    session.publish_params(v);
    if (r->restart_count) session.restart_energy_count();
  }
  // each try is written as it closes (a failed write is tried again at the next)
  if (g.unwritten() > 0 && g.tries().size() != st.guide_flushed_at) {
    st.guide_flushed_at = g.tries().size();
    guide_wrote(st, g.flush());
  }

  ImGui::Separator();
  ImGui::PushTextWrapPos(0.0f);
  ImGui::Text("Guided demo, step %d of %d: %s", g.step_number(), kGuidedSteps, g.heading());
  remember(st, "tune.guide_step");
  ImGui::TextUnformatted(g.text().c_str());
  ImGui::PopTextWrapPos();
  remember(st, "tune.guide_text");
  const bool last = g.step() == GuidedStep::kCompare;
  const bool done = g.step_done() && !last;
  if (done) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.2f, 0.55f, 0.25f, 1));
  const bool next = ImGui::Button(last ? "again" : done ? "next" : "skip");
  if (done) ImGui::PopStyleColor();
  remember(st, "tune.guide_next");
  ImGui::SameLine();
  bool back = false;
  if (g.step() != GuidedStep::kTouch) {
    back = ImGui::Button("back");
    remember(st, "tune.guide_back");
    ImGui::SameLine();
  }
  const bool end = ImGui::Button("end");
  remember(st, "tune.guide_end");
  ImGui::SameLine();
  char who[64];
  std::snprintf(who, sizeof who, "%s", st.guide_who.c_str());
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  if (ImGui::InputText("name", who, sizeof who)) {
    st.guide_who = who;
    g.set_who(who);
  }
  ImGui::PushTextWrapPos(0.0f);
  if (const std::optional<GuidedTry>& t = g.current())
    ImGui::TextDisabled("trying K %.0f, B %.2f%s: touched %.1f s; the wall generated %.1f mJ, %.2f mJ of it in a "
                        "buzz (one is over %.1f)%s", t->K_N_m, t->B_N_s_m, t->controller ? ", controller" : "",
                        t->touched_s, 1e3 * t->generated_J, 1e3 * t->buzz_J, 1e3 * kGuidedBuzz_J,
                        t->at_limit() ? "; the force is at its limit: push lighter" : "");
  else if (!g.tries().empty()) {
    const GuidedTry& l = g.tries().back();
    ImGui::TextDisabled("last try: K %.0f, B %.2f%s: %s%s (the wall generated %.1f mJ)", l.K_N_m, l.B_N_s_m,
                        l.controller ? ", controller" : "", l.verdict(),
                        l.disturbed ? " by a fault or a stall of the loop, not judged" : "", 1e3 * l.generated_J);
  } else
    ImGui::TextDisabled("no try yet: a try is a push into the wall with one K and B");
  ImGui::PopTextWrapPos();
  ImGui::Separator();
  if (back) g.back();
  if (next && !last) g.next();
  if ((next && last) || end) {
    const std::size_t before = st.guide_written;
    const Status r = end_guide(st);  // g is gone when it ends
    const std::size_t written = st.guide_written - before;
    const std::string csv = st.guide_csv.string();
    guide_wrote(st, r);
    if (r) {
      // the gains as they were before the demo
      session.publish_params(st.guide_started_params);
      session.set_passivity_controller(st.guide_started_controller);
      char back_to[160];
      std::snprintf(back_to, sizeof back_to, "; the wall is back at K %.0f N/m, B %.2f N s/m, the controller %s",
                    st.guide_started_params[scenes::kWallStiffness], st.guide_started_params[scenes::kWallDamping],
                    st.guide_started_controller ? "on" : "off");
      st.message = "guided demo: " + tries_text(written) + " in " + csv + back_to;
      if (next) st.guide.emplace(st.guide_who, st.map_folder / kGuidedCsv);
    }
  }
}

}  // namespace

bool finish_guide(PanelState& st, std::ostream& out, std::ostream& err) {
  if (const Status r = end_guide(st); !r) {
    // the window closes: the tries are shown here, to be kept, since the file could not take them
    err << "falconry: " << r.message() << "; the window is closing, so here they are (save them as a CSV):\n"
        << GuidedWall::header() << st.guide->unwritten_rows();
    return false;
  }
  if (st.guide_written > 0) out << "guided demo: " << tries_text(st.guide_written) << " written to " << st.guide_csv.string() << '\n';
  return true;
}

void PlotHistory::add(const engine::HapticSnapshot& s) {
  for (std::size_t k = 0; k < 3; ++k) {
    force[k].v[static_cast<std::size_t>(next)] = static_cast<float>(s.force_N[static_cast<int>(k)]);
    torque[k].v[static_cast<std::size_t>(next)] = static_cast<float>(s.torque_Nm[static_cast<int>(k)]);
    position[k].v[static_cast<std::size_t>(next)] = static_cast<float>(s.tool_position_m[static_cast<int>(k)]);
  }
  for (std::size_t k = 0; k < 9; ++k) joint[k].v[static_cast<std::size_t>(next)] = static_cast<float>(s.joint_torque_Nm[k]);
  t_s.v[static_cast<std::size_t>(next)] = static_cast<float>(s.t_s);
  dissipated_J.v[static_cast<std::size_t>(next)] = static_cast<float>(engine::dissipated_energy_J(s));
  disturbed.v[static_cast<std::size_t>(next)] = engine::energy_disturbed(s) ? 1.0f : 0.0f;
  next = (next + 1) % kHistory;
  count = std::min(count + 1, kHistory);
}

void PlotHistory::ordered(const Series& series, std::vector<float>& out) const {
  out.resize(static_cast<std::size_t>(count));
  const int first = count < kHistory ? 0 : next;
  for (int i = 0; i < count; ++i) out[static_cast<std::size_t>(i)] = series.v[static_cast<std::size_t>((first + i) % kHistory)];
}

EnergyTrend energy_trend(const PlotHistory& h) {
  EnergyTrend e;
  std::vector<float> t, d, off;
  h.ordered(h.t_s, t);
  h.ordered(h.dissipated_J, d);
  h.ordered(h.disturbed, off);
  if (d.empty()) return e;
  double highest = d.front();
  bool was_off = true;  // a ramp the history begins in (the start's) is not counted
  for (std::size_t i = 0; i < d.size(); ++i) {
    const bool is_off = off[i] != 0.0f;
    // a fault's or a stall's fall is not the gains': the count starts again after it
    if (is_off) {
      e.disturbances += !was_off;
      highest = d[i];
    }
    was_off = is_off;
    highest = std::max(highest, double(d[i]));
    e.generated_J = std::max(e.generated_J, highest - d[i]);
  }
  e.seconds = t.back() - t.front();
  return e;
}

void draw_panel(Session& session, PanelState& st, const engine::HapticSnapshot* s, float width, float height,
                float panel_width) {
  // on the right, the window's height; its left edge drags (from 300 points
  // to most of the window), and the scene takes what is left
  const float min_width = std::min(300.0f, width), max_width = std::max(min_width, 0.8f * width);
  const float w = std::clamp(st.width > 0.0f ? st.width : panel_width, min_width, max_width);
  ImGui::SetNextWindowPos(ImVec2(width - w, 0.0f), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(w, height), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(min_width, height), ImVec2(max_width, height));
  ImGui::Begin("Falconry", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  st.width = ImGui::GetWindowWidth();
  if (st.map_widgets) {
    const ImVec2 p = ImGui::GetWindowPos();
    st.widgets["panel"] = {p.x, p.y, st.width, height};
  }
  // the sections scroll; the record line and the last message stay in view below them
  // the message's room is fixed (three lines, a longer one scrolls), so the
  // record button stays where it was whatever the message says
  const float message_h = 3.0f * ImGui::GetTextLineHeightWithSpacing() + ImGui::GetStyle().ItemSpacing.y;
  const float footer_h = 2.0f * ImGui::GetFrameHeightWithSpacing() + ImGui::GetStyle().ItemSpacing.y + message_h;
  ImGui::BeginChild("sections", ImVec2(0.0f, -footer_h));

  // --- scene and device ---
  if (ImGui::CollapsingHeader("Scene and device", ImGuiTreeNodeFlags_DefaultOpen)) {
    combo("scene", st.scene, scenes::scene_names());
    combo("device", st.device, device_names());
    if (ImGui::Button("switch")) st.switch_requested = true;
    remember(st, "switch");
    if (DeviceRig* rig = session.rig(); rig && rig->hand() && !rig->hand()->scripted() && session.scene()) {
      ImGui::SetNextItemWidth(0.5f * ImGui::GetContentRegionAvail().x);
      ImGui::SliderFloat("mouse sensitivity", &st.mouse_sensitivity, 0.1f, 10.0f, "%.2f x",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
      remember(st, "mouse_sensitivity");
      const scenes::MouseMapping m =
          session.scene()->mouse(s ? s->params : session.published_params());
      ImGui::TextWrapped("mouse: %.3f mm and %.2f degrees a pixel; keys 1 to 4 (Space: 1) press the device's buttons",
                         1e3 * st.mouse_sensitivity * m.metres_per_px,
                         180.0 / M_PI * st.mouse_sensitivity * m.rad_per_px);
    }
  }

  // --- status ---
  if (s && s->link.active && ImGui::CollapsingHeader("Link", ImGuiTreeNodeFlags_DefaultOpen)) {
    const engine::LinkFigures& l = s->link;
    ImGui::TextWrapped("%s", scenes::link_line(l).c_str());
    ImGui::TextWrapped("%llu packets from the %s: %llu lost, %llu reordered; down %llu time%s; %llu session%s",
                       static_cast<unsigned long long>(l.received), l.slave ? "master" : "slave",
                       static_cast<unsigned long long>(l.lost), static_cast<unsigned long long>(l.reordered),
                       static_cast<unsigned long long>(l.drops), l.drops == 1 ? "" : "s",
                       static_cast<unsigned long long>(l.sessions), l.sessions == 1 ? "" : "s");
    // the passivity layer's books: what entered and left this end's port, and what the other end put in
    ImGui::TextWrapped("energy here: in %.1f mJ, out %.1f mJ; the other end's in %.1f mJ", 1e3 * l.energy_in_J,
                       1e3 * l.energy_out_J, 1e3 * l.remote_in_J);
    if (l.channel == static_cast<std::uint8_t>(engine::ChannelKind::kTdpa) && !l.slave)
      ImGui::TextWrapped("TDPA holding back %.3f N now", l.held_back_N);
    if (l.share < 1.0 && l.up && !l.slave) ImGui::TextWrapped("force ramping back: %.0f %%", 100.0 * l.share);
  }
  if (ImGui::CollapsingHeader("Device status", ImGuiTreeNodeFlags_DefaultOpen)) {
    // a headless frame is drawn from the run's rows once the run is over: it says so, and when
    const bool replay = st.replay_t_s >= 0.0;
    if (replay) ImGui::TextWrapped("replay of the run at t = %.2f s: %s", st.replay_t_s, session.message().c_str());
    else ImGui::TextWrapped("%s: %s", to_string(session.phase()), session.message().c_str());
    if (DeviceRig* rig = session.rig(); rig && !replay && session.phase() == SessionPhase::kRunning) {
      for (const auto& f : rig->falcons())
        ImGui::TextWrapped("%s: %s, firmware %s, homed %c%c%c", f.name.c_str(), f.phase.c_str(), f.firmware ? "yes" : "no",
                    f.homed[0] ? '1' : '-', f.homed[1] ? '2' : '-', f.homed[2] ? '3' : '-');
      if (!rig->wrist_status().empty()) ImGui::TextWrapped("%s", rig->wrist_status().c_str());
    }
    if (s) {
      const engine::LoopSummary l = session.live_summary();
      ImGui::Text("connected %s   buttons %c%c%c%c", (s->faults & engine::kFaultDisconnected) ? "no" : "yes",
                  (s->buttons & 1) ? '1' : '-', (s->buttons & 2) ? '2' : '-', (s->buttons & 4) ? '3' : '-',
                  (s->buttons & 8) ? '4' : '-');
      if (!session.simulated_clock())
        ImGui::TextWrapped("loop %.1f Hz, period error p50 %.0f p99 %.0f p99.9 %.0f max %.0f us", l.achieved_rate_hz,
                  us(l.period_error_p50), us(l.period_error_p99), us(l.period_error_p999), us(l.period_error_max));
      if (session.simulated_clock())
        ImGui::TextWrapped("simulated clock: the loop is not timed (it runs as fast as it can); ramp %.0f %%",
                           100.0 * s->ramp);
      else
        ImGui::TextWrapped("compute p50 %.1f us, overruns %llu, ramp %.0f %%", us(l.compute_p50),
                           static_cast<unsigned long long>(s->overruns), 100.0 * s->ramp);
      // what holds now, and what came up before and passed, by name
      ImGui::TextWrapped("faults now:%s", engine::fault_text(s->faults).c_str());
      if (s->fault_count)
        ImGui::TextWrapped("  %u came up so far:%s", s->fault_count, engine::fault_text(s->faults_seen).c_str());
      ImGui::TextWrapped("device faults now:%s", devices::device_fault_text(s->device_faults).c_str());
      if (s->device_fault_count)
        ImGui::TextWrapped("  %u came up so far:%s", s->device_fault_count,
                           devices::device_fault_text(s->device_faults_seen).c_str());
      if (s->device_faults && ImGui::IsItemHovered()) {
        std::string tip;
        for (const devices::DeviceFaultName& n : devices::device_fault_names())
          if (s->device_faults & n.bit) tip += std::string(n.name) + ": " + n.what + "\n";
        ImGui::SetTooltip("%s", tip.c_str());
      }
      if (ImGui::Button("clear fault")) session.clear_fault();
      remember(st, "clear_fault");
    }
  }

  // --- gains and limits ---
  if (scenes::Scene* scene = session.scene();
      scene && ImGui::CollapsingHeader("Gains and limits", ImGuiTreeNodeFlags_DefaultOpen)) {
    scenes::ParamValues v = session.published_params();
    bool changed = false;
    const auto& params = scene->params();
    const scenes::ParamValues start = session.started_params();
    for (std::size_t i = 0; i < params.size(); ++i) changed |= gain(st, params[i], v[i], start[i]);
    if (changed) session.publish_params(v);
    const Session::HandDamping hand = session.hand_damping();
    if (const auto pc = scene->passivity(v, 1.0 / session.rate_hz(), hand.b_N_s_m); s && pc) {
      // Colgate and Schenkel's bound, with what it assumes and what to do
      const double hz = session.rate_hz(), b = pc->physical_damping_N_s_m;
      ImGui::PushTextWrapPos(0.0f);
      if (pc->passive())
        ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1),
                           "passive at %.0f Hz: KT/2 + |B| = %.2f N s/m, under b = %.1f N s/m (%s)",
                           hz, pc->required_damping_N_s_m, b, hand.whose);
      else if (pc->max_stiffness_N_m > 0.0)
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1),
                           "NOT passive at %.0f Hz: KT/2 + |B| = %.2f N s/m is over b = %.1f N s/m (%s): lower K "
                           "under %.0f N/m, or B, or raise --rate",
                           hz, pc->required_damping_N_s_m, b, hand.whose, pc->max_stiffness_N_m);
      else
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1),
                           "NOT passive at %.0f Hz: the damping B alone is over b = %.1f N s/m (%s): lower B under "
                           "%.1f N s/m",
                           hz, b, hand.whose, b);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Colgate and Schenkel (1997): a wall K, B sampled every T is passive if b > KT/2 + |B|,\n"
                          "b the damping of the hand on the device (the Falcon's own friction, a few tenths, left out)");
      ImGui::PopTextWrapPos();
    }
    engine::ForceLimits l = session.limits();
    bool limits_changed = false;
    for (const auto& p : engine::force_limit_params()) {
      double value = p.get(l);
      if (gain(st, p.spec, value, p.get(session.started_limits()))) {
        p.set(l, value);
        limits_changed = true;
      }
    }
    if (limits_changed) session.set_limits(l);
    char path[256];
    std::snprintf(path, sizeof path, "%s", st.preset_path.c_str());
    if (ImGui::InputText("preset", path, sizeof path)) st.preset_path = path;
    if (ImGui::Button("save preset")) {
      const Status r = save_preset(st.preset_path, *scene, session.published_params(), session.limits());
      st.message = r ? "saved " + st.preset_path : r.message();
    }
    ImGui::SameLine();
    if (ImGui::Button("load preset")) {
      scenes::ParamValues pv = session.published_params();
      engine::ForceLimits pl = session.limits();
      const Status r = load_preset(st.preset_path, *scene, pv, pl);
      if (r) {
        session.publish_params(pv);
        session.set_limits(pl);
      }
      st.message = r ? "loaded " + st.preset_path : r.message();
    }
    if (s) ImGui::Text("in effect on the haptic thread: %llu sets taken", static_cast<unsigned long long>(s->params_applied));
  }

  // --- tuning: what the passivity observer sees ---
  if (s && ImGui::CollapsingHeader("Tune", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (session.scene_name() == scenes::WallScene::kName) draw_guide(st, session, *s);
    else if (st.guide) guide_wrote(st, end_guide(st));  // a switch away from the wall ends it, its tries kept
    const EnergyTrend e = energy_trend(st.history);
    ImGui::PushTextWrapPos(0.0f);
    if (e.generated_J > engine::kGeneratingMuch_J)
      ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1), "GENERATING ENERGY: what the scene dissipated fell by %.1f mJ "
                         "within the plot's %.0f s. Lower the stiffness, add damping, or turn the passivity "
                         "controller on", 1e3 * e.generated_J, e.seconds);
    else if (e.generated_J > engine::kGeneratingSome_J)
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1), "generating a little: a fall of %.1f mJ within the plot's %.0f s "
                         "(the hand's damping takes it up)", 1e3 * e.generated_J, e.seconds);
    else
      ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "passive within the plot's %.0f s: nothing generated", e.seconds);
    remember(st, "tune.energy");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Hannaford and Ryu's passivity observer on the tool: the work the hand did on the device, less "
                        "what the scene's springs hold.\nIt only rises while the rendering is passive; each fall is "
                        "energy the rendering made.");
    if (e.disturbances)
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1), "%d %s of the loop within the plot: the force ramping in "
                         "after a fault makes energy no gain made, left out", e.disturbances,
                         e.disturbances == 1 ? "fault or stall" : "faults or stalls");
    ImGui::PopTextWrapPos();
    std::vector<float> d;
    st.history.ordered(st.history.dissipated_J, d);
    for (float& v : d) v *= 1e3f;
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "dissipated since the count began: %.1f mJ",
                  1e3 * engine::dissipated_energy_J(*s));
    plot_line("energy", d, overlay, 1.0f, 40);
    remember(st, "tune.energy_plot");
    if (ImGui::SmallButton("count from now")) session.restart_energy_count();
    remember(st, "tune.restart_count");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("the observer forgets what was generated so far and counts from here (the controller then "
                        "pays back only what is generated from now)");
    if (const scenes::Scene* scene = session.scene())
      if (const auto pc = scene->passivity(session.published_params(), 1.0 / session.rate_hz(),
                                           session.hand_damping().b_N_s_m))
        draw_zwidth_map(st, session, *pc);
    bool controller = session.passivity_controller();
    if (ImGui::Checkbox("passivity controller", &controller)) session.set_passivity_controller(controller);
    remember(st, "tune.controller");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("adds a damper on the tool while the observer counts generated energy, to dissipate it "
                        "(Hannaford and Ryu 2002); off by default");
    if (s->controller_damping_N_s_m > 0.0 || s->controller_damping_Nm_s_rad > 0.0) {
      // it pays back what was generated since the count began, not only within the plot
      // (engine::passivity_control: the count less what the springs hold, on each channel)
      ImGui::PushTextWrapPos(0.0f);
      ImGui::Text("paying back %.3f mJ generated since the count began: damping %.1f N s/m, %.2f N m s/rad",
                  -1e3 * std::min(0.0, s->energy_J - s->stored_energy_J) - 1e3 * std::min(0.0, s->energy_rotation_J),
                  s->controller_damping_N_s_m, s->controller_damping_Nm_s_rad);
      ImGui::PopTextWrapPos();
    }
  }

  // --- plots ---
  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) {
    // no plot is narrower than 50 mN or 5 mN m: what a hand can feel
    plot("force", st.history, st.history.force, "N", kPlotMinForceSpan_N);
    // a single Falcon renders no torque and has three joints: no plots of zeros
    const DeviceRig* rig = session.rig();
    const bool turns = !rig || rig->choice().kind != DeviceKind::kFalcon;
    if (turns) plot("torque", st.history, st.history.torque, "N m", kPlotMinTorqueSpan_Nm);
    else ImGui::TextDisabled("torque: none (a single Falcon renders force only)");
    std::vector<float> v;
    for (std::size_t j = 0; j < (turns ? 6u : 3u); ++j) {
      st.history.ordered(st.history.joint[j], v);
      char overlay[48];
      std::snprintf(overlay, sizeof overlay, "joint %zu %.4f N m", j + 1, v.empty() ? 0.0f : v.back());
      plot_line("joint" + std::to_string(j), v, overlay, kPlotMinTorqueSpan_Nm, 26);
    }
    // the wall's force law (its surface is normal to x); the other scenes have none along x
    if (session.scene_name() == scenes::WallScene::kName) {
      ImGui::TextUnformatted("position x against force x");
      scatter(st.history);
    }
  }

  ImGui::EndChild();
  ImGui::Separator();

  // --- record and screenshot, and the last message: always in view ---
  {
    char path[256];
    std::snprintf(path, sizeof path, "%s", st.record_path.c_str());
    if (ImGui::InputText("csv", path, sizeof path)) st.record_path = path;
    if (!session.recording()) {
      const bool start = ImGui::Button("record");
      remember(st, "record");
      if (start) {
        std::string error;
        st.message = session.start_recording(st.record_path, error) ? "recording to " + st.record_path : error;
      }
    } else {
      const bool stop = ImGui::Button("stop recording");
      remember(st, "stop_recording");
      if (stop) {
        std::string error;
        const std::uint64_t rows = session.stop_recording(&error);
        st.message = error.empty() ? "wrote " + std::to_string(rows) + " rows to " + st.record_path : error;
        st.record_path = next_free_path(st.record_path);  // the next recording does not overwrite this one
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("screenshot")) st.screenshot_requested = true;
    ImGui::SameLine();
    ImGui::Checkbox("vsync", &st.vsync);
  }
  ImGui::BeginChild("message", ImVec2(0.0f, message_h - ImGui::GetStyle().ItemSpacing.y));
  if (!st.message.empty()) {
    ImGui::TextWrapped("%s", st.message.c_str());
    remember(st, "message");
  }
  ImGui::EndChild();
  ImGui::End();
}

void draw_overlay(const std::string& text, float scene_width) {
  if (text.empty()) return;
  ImGui::SetNextWindowPos(ImVec2(12, 12), ImGuiCond_Always);
  // within the scene, left of the panel: a long line wraps
  const float w = std::max(120.0f, scene_width - 24.0f);
  ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(w, FLT_MAX));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("##overlay", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  ImGui::SetWindowFontScale(1.3f);
  ImGui::PushTextWrapPos(w - 16.0f);
  ImGui::TextUnformatted(text.c_str());
  ImGui::PopTextWrapPos();
  ImGui::End();
}

void draw_help(PanelState& st) {
  if (!st.show_help) return;
  ImGui::SetNextWindowPos(ImVec2(20, 70), ImGuiCond_Always);  // below the scene's score line
  ImGui::Begin("Help (F1)", &st.show_help, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::TextUnformatted(
      "Emulated device (no hardware):\n"
      "  left-drag      move the grip in the view plane\n"
      "                 (ball and beam: tilt the plate, 0.1 degrees a pixel)\n"
      "  right-drag     rotate the grip (6-DOF and 5-DOF)\n"
      "  wheel          push the grip away / pull it toward you\n"
      "  a gamepad      left stick as left-drag, right stick as right-drag,\n"
      "                 triggers push and pull, A B X Y the buttons 1 to 4\n"
      "  1 2 3 4        hold the device's buttons (Space: button 1;\n"
      "                 needle: the clutch, ball and beam: re-level)\n"
      "  the panel's mouse sensitivity scales all of these\n"
      "Camera:\n"
      "  middle-drag    orbit     shift+middle-drag  pan\n"
      "  ctrl+wheel     zoom      C  orbit / walk camera\n"
      "  W A S D Q E    walk (walk camera)\n"
      "Keys:\n"
      "  F1 this help   V vsync   Esc quit\n"
      "  F12 screenshot: screenshot_N.png in the --out folder (the panel says where)");
  ImGui::End();
}

}  // namespace falconry::app
