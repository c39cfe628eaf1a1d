#include "scenes/needle/tissue.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace falconry::scenes {

namespace {
constexpr int kShaftPieces = 8;  // the inserted shaft, for its lateral resistance
}

TissueConfig skin_over_wax() {
  TissueConfig c;
  TissueLayer& skin = c.layers[0];
  skin = TissueLayer{};  // the defaults are the skin's: 2 mm, a stiff surface that gives way at 1.5 N
  TissueLayer& wax = c.layers[1];
  wax.thickness_m = 0.04;
  wax.k1_N_m = 0.0;
  wax.k2_N_m2 = 0.0;
  wax.puncture_N = 0.0;  // no membrane: once through the skin, the tip cuts wax
  wax.coulomb_in_N_m = 15.0;
  wax.coulomb_out_N_m = 12.0;
  wax.viscous_N_s_m2 = 60.0;
  wax.stick_N_m = 20.0;
  wax.cutting_N = 0.25;
  wax.lateral_N_m2 = 1.0e4;
  wax.damping_N_s_m = 1.0;
  return c;
}

TissuePhantom::TissuePhantom(const TissueConfig& config) : config_(config) { holes_.reserve(kMaxHoles); }

double TissuePhantom::layer_top(int i) const { return i == 0 ? 0.0 : config_.layers[0].thickness_m; }

double TissuePhantom::friction_per_m(const TissueLayer& l, double v) const {
  if (v > l.stick_band_m_s) return l.coulomb_in_N_m + l.viscous_N_s_m2 * v;
  if (v < -l.stick_band_m_s) return -l.coulomb_out_N_m + l.viscous_N_s_m2 * v;
  if (l.stick_band_m_s <= 0.0) return 0.0;      // no band: exactly still, no force
  return l.stick_N_m * v / l.stick_band_m_s;  // stuck: a steep slope up to the stick force
}

TissueForce TissuePhantom::update(const NeedleTip& n) {
  TissueForce out;
  const double depth = config_.surface_z_m - n.tip_m.z();
  const Vec2 xy(n.tip_m.x(), n.tip_m.y());
  const bool over = (xy - config_.centre_m).cwiseAbs().maxCoeff() <= config_.half_size_m;
  if (!inserted_) {
    if (depth <= 0.0 || !over) return out;
    // first touch: the entry point, and whether it is an old hole
    inserted_ = true;
    entry_ = Vec3(n.tip_m.x(), n.tip_m.y(), config_.surface_z_m);
    path_ = n.axis.normalized();
    punctured_ = {false, false};
    hole_ = -1;
    for (std::size_t h = 0; h < holes_.size(); ++h)
      if ((holes_[h].at_m - xy).norm() <= config_.hole_radius_m) hole_ = static_cast<int>(h);
    if (hole_ >= 0) punctured_[0] = true;  // through an old puncture: no skin to push
  }
  if (depth <= 0.0) {  // withdrawn: out of the tissue
    inserted_ = false;
    return out;
  }
  out.in_contact = true;
  out.depth_m = depth;
  const Vec3 axis = n.axis.normalized();
  const double v = n.velocity_m_s.dot(axis);  // > 0 inserting
  // the shaft inside, along the cut path: depth / cos(angle from the vertical)
  const double cos_in = std::max(0.2, -path_.z());
  double axial = 0.0;  // along -axis: out of the tissue

  // the first unpunctured layer whose top the tip has reached pushes back
  int pushing = -1;
  for (int i = 0; i < 2; ++i) {
    const double top = layer_top(i);
    if (depth < top) break;
    const double bottom = top + config_.layers[static_cast<std::size_t>(i)].thickness_m;
    out.layer = depth < bottom ? i : std::min(1, i + 1);
    if (!punctured_[static_cast<std::size_t>(i)]) {
      pushing = i;
      break;
    }
  }
  if (pushing >= 0) {
    const TissueLayer& l = config_.layers[static_cast<std::size_t>(pushing)];
    const double z = depth - layer_top(pushing);
    const double f = l.k1_N_m * z + l.k2_N_m2 * z * z;
    if (f >= l.puncture_N) {
      punctured_[static_cast<std::size_t>(pushing)] = true;
      if (pushing == 0 && hole_ < 0 && holes_.size() < kMaxHoles) {
        holes_.push_back(Hole{Vec2(entry_.x(), entry_.y()), 0.0});
        hole_ = static_cast<int>(holes_.size()) - 1;
      }
    } else {
      axial += f + l.damping_N_s_m * v;
      if (pushing == 0) out.dimple_m = z;
    }
  }

  // friction along the inserted shaft, layer by layer, where the tip has passed
  // the layer's surface; cutting at the tip in uncut tissue
  const double reach = out.dimple_m > 0.0 ? 0.0 : depth;  // a dimpling surface holds the shaft out
  double inserted_len = 0.0, lateral_k = 0.0;
  for (int i = 0; i < 2; ++i) {
    if (!punctured_[static_cast<std::size_t>(i)]) break;
    const TissueLayer& l = config_.layers[static_cast<std::size_t>(i)];
    const double top = layer_top(i), bottom = top + l.thickness_m;
    const double inside = (std::clamp(reach, top, bottom) - top) / cos_in;
    axial += inside * friction_per_m(l, v);
    inserted_len += inside;
    lateral_k += inside * l.lateral_N_m2;
    const double track = hole_ >= 0 ? holes_[static_cast<std::size_t>(hole_)].track_depth_m : 0.0;
    if (v > 0.0 && reach > top && reach <= bottom && reach > track) axial += l.cutting_N;
  }
  if (hole_ >= 0) {
    Hole& h = holes_[static_cast<std::size_t>(hole_)];
    h.track_depth_m = std::max(h.track_depth_m, reach);
  }
  out.force_N = -axial * axis;

  // lateral: each piece of inserted shaft back toward the cut path
  if (inserted_len > 0.0) {
    const double k_per_m = lateral_k / inserted_len;
    const double piece = inserted_len / kShaftPieces;
    for (int k = 0; k < kShaftPieces; ++k) {
      const double s = (k + 0.5) * piece;  // from the tip, up the shaft
      const Vec3 on_shaft = n.tip_m - s * axis;
      // the nearest point of the path line through the entry point
      const Vec3 rel = on_shaft - entry_;
      const Vec3 off = rel - rel.dot(path_) * path_;
      const Vec3 f = -k_per_m * piece * off;
      out.force_N += f;
      out.torque_Nm += (on_shaft - n.tip_m).cross(f);
    }
  }
  return out;
}

}  // namespace falconry::scenes
