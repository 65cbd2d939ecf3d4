#include "otl/synth/camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "otl/synth/det_trig.hpp"

namespace otl::synth {
namespace {

/// Inverse of a row-major 3x3 matrix by cofactors (the calibration rotations are
/// well conditioned).
void invert3(const double m[9], double out[9]) noexcept {
  const double c00 = m[4] * m[8] - m[5] * m[7];
  const double c01 = m[5] * m[6] - m[3] * m[8];
  const double c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  out[0] = c00 / det;
  out[1] = (m[2] * m[7] - m[1] * m[8]) / det;
  out[2] = (m[1] * m[5] - m[2] * m[4]) / det;
  out[3] = c01 / det;
  out[4] = (m[0] * m[8] - m[2] * m[6]) / det;
  out[5] = (m[2] * m[3] - m[0] * m[5]) / det;
  out[6] = c02 / det;
  out[7] = (m[1] * m[6] - m[0] * m[7]) / det;
  out[8] = (m[0] * m[4] - m[1] * m[3]) / det;
}

void mul3(const double m[9], const double v[3], double out[3]) noexcept {
  for (int r = 0; r < 3; ++r) out[r] = m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2];
}

void rotation_of(const double m34[12], double out[9]) noexcept {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[3 * r + c] = m34[4 * r + c];
  }
}

/// The 8 corners (sensor frame) of a primitive's bounding box.
void corners_of(const Primitive& p, double out[8][3]) noexcept {
  const bool box = p.kind == Primitive::Kind::box;
  const double hl = box ? p.half_length : p.radius;
  const double hw = box ? p.half_width : p.radius;
  const double c = box ? p.cos_yaw : 1.0;
  const double s = box ? p.sin_yaw : 0.0;
  for (int k = 0; k < 8; ++k) {
    const double a = (k & 1) ? hl : -hl;
    const double b = (k & 2) ? hw : -hw;
    out[k][0] = p.cx + a * c - b * s;
    out[k][1] = p.cy + a * s + b * c;
    out[k][2] = (k & 4) ? p.z1 : p.z0;
  }
}

int truncation_level(double fraction) noexcept { return fraction < 0.05 ? 0 : (fraction < 0.5 ? 1 : 2); }
int occlusion_level(double visible) noexcept { return visible >= 0.9 ? 0 : (visible >= 0.5 ? 1 : 2); }

}  // namespace

const KittiCalibration& KittiCalibration::tracking_0000() noexcept {
  static const KittiCalibration kCalibration = {
      {{7.215377e+02, 0.0, 6.095593e+02, 0.0, 0.0, 7.215377e+02, 1.728540e+02, 0.0, 0.0, 0.0, 1.0, 0.0},
       {7.215377e+02, 0.0, 6.095593e+02, -3.875744e+02, 0.0, 7.215377e+02, 1.728540e+02, 0.0, 0.0, 0.0, 1.0, 0.0},
       {7.215377e+02, 0.0, 6.095593e+02, 4.485728e+01, 0.0, 7.215377e+02, 1.728540e+02, 2.163791e-01, 0.0, 0.0, 1.0,
        2.745884e-03},
       {7.215377e+02, 0.0, 6.095593e+02, -3.395242e+02, 0.0, 7.215377e+02, 1.728540e+02, 2.199936e+00, 0.0, 0.0, 1.0,
        2.729905e-03}},
      {9.999239e-01, 9.837760e-03, -7.445048e-03, -9.869795e-03, 9.999421e-01, -4.278459e-03, 7.402527e-03,
       4.351614e-03, 9.999631e-01},
      {7.533745e-03, -9.999714e-01, -6.166020e-04, -4.069766e-03, 1.480249e-02, 7.280733e-04, -9.998902e-01,
       -7.631618e-02, 9.998621e-01, 7.523790e-03, 1.480755e-02, -2.717806e-01},
      {9.999976e-01, 7.553071e-04, -2.035826e-03, -8.086759e-01, -7.854027e-04, 9.998898e-01, -1.482298e-02,
       3.195559e-01, 2.024406e-03, 1.482454e-02, 9.998881e-01, -7.997231e-01}};
  return kCalibration;
}

void KittiCalibration::velo_to_rect(const double velo[3], double rect[3]) const noexcept {
  double cam[3];
  for (int r = 0; r < 3; ++r) {
    cam[r] = tr_velo_cam[4 * r] * velo[0] + tr_velo_cam[4 * r + 1] * velo[1] + tr_velo_cam[4 * r + 2] * velo[2] +
             tr_velo_cam[4 * r + 3];
  }
  mul3(r_rect, cam, rect);
}

bool KittiCalibration::project(const double rect[3], double& u, double& v) const noexcept {
  const double* m = p[2];
  const double w = m[8] * rect[0] + m[9] * rect[1] + m[10] * rect[2] + m[11];
  if (w <= 0.1) return false;
  u = (m[0] * rect[0] + m[1] * rect[1] + m[2] * rect[2] + m[3]) / w;
  v = (m[4] * rect[0] + m[5] * rect[1] + m[6] * rect[2] + m[7]) / w;
  return true;
}

void KittiCalibration::camera_ray(double u, double v, Ray& ray) const noexcept {
  // P2 = K [I | t]: the camera centre is -t = -K^-1 p4 and pixel rays are K^-1 (u, v, 1).
  const double* m = p[2];
  const double k[9] = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]};
  double k_inv[9], r_inv[9], tr_rot[9], tr_inv[9];
  invert3(k, k_inv);
  invert3(r_rect, r_inv);
  rotation_of(tr_velo_cam, tr_rot);
  invert3(tr_rot, tr_inv);
  const double p4[3] = {m[3], m[7], m[11]};
  double t[3], centre_rect[3], centre_cam[3], centre_velo[3];
  mul3(k_inv, p4, t);
  for (int i = 0; i < 3; ++i) centre_rect[i] = -t[i];
  mul3(r_inv, centre_rect, centre_cam);
  for (int i = 0; i < 3; ++i) centre_cam[i] -= tr_velo_cam[4 * i + 3];
  mul3(tr_inv, centre_cam, centre_velo);
  const double pixel[3] = {u, v, 1.0};
  double d_rect[3], d_cam[3], d_velo[3];
  mul3(k_inv, pixel, d_rect);
  mul3(r_inv, d_rect, d_cam);
  mul3(tr_inv, d_cam, d_velo);
  const double norm = std::sqrt(d_velo[0] * d_velo[0] + d_velo[1] * d_velo[1] + d_velo[2] * d_velo[2]);
  ray.ox = centre_velo[0];
  ray.oy = centre_velo[1];
  ray.oz = centre_velo[2];
  ray.dx = d_velo[0] / norm;
  ray.dy = d_velo[1] / norm;
  ray.dz = d_velo[2] / norm;
}

std::string KittiCalibration::tracking_text() const {
  std::string text;
  char number[32];
  auto line = [&](const char* name, const double* values, int count) {
    text += name;
    for (int i = 0; i < count; ++i) {
      std::snprintf(number, sizeof number, " %.12e", values[i]);
      text += number;
    }
    text += '\n';
  };
  line("P0:", p[0], 12);
  line("P1:", p[1], 12);
  line("P2:", p[2], 12);
  line("P3:", p[3], 12);
  line("R_rect", r_rect, 9);
  line("Tr_velo_cam", tr_velo_cam, 12);
  line("Tr_imu_velo", tr_imu_velo, 12);
  return text;
}

bool AgentBox::contains(double x, double y, double z, double margin, double bottom_skip) const noexcept {
  const double dx = x - cx;
  const double dy = y - cy;
  const double along = cos_yaw * dx + sin_yaw * dy;
  const double across = -sin_yaw * dx + cos_yaw * dy;
  return std::fabs(along) <= 0.5 * length + margin && std::fabs(across) <= 0.5 * width + margin &&
         z >= z_bottom + bottom_skip - margin && z <= z_bottom + height + margin;
}

bool Camera::image_box(const std::vector<Primitive>& primitives, int owner, double box[4]) const {
  box[0] = box[1] = 1e300;
  box[2] = box[3] = -1e300;
  bool any = false;
  for (const Primitive& p : primitives) {
    if (p.owner != owner) continue;
    double corners[8][3];
    corners_of(p, corners);
    for (const auto& corner : corners) {
      double rect[3], u = 0.0, v = 0.0;
      calibration_.velo_to_rect(corner, rect);
      if (!calibration_.project(rect, u, v)) return false;  // partly behind the camera: not labelled
      box[0] = std::min(box[0], u);
      box[1] = std::min(box[1], v);
      box[2] = std::max(box[2], u);
      box[3] = std::max(box[3], v);
      any = true;
    }
  }
  return any;
}

double Camera::visible_fraction(const std::vector<Primitive>& primitives, int owner, const double box[4]) const {
  int own = 0, hidden = 0;
  for (int i = 0; i < kVisibilitySamples; ++i) {
    for (int j = 0; j < kVisibilitySamples; ++j) {
      const double u = box[0] + (box[2] - box[0]) * (static_cast<double>(i) + 0.5) / kVisibilitySamples;
      const double v = box[1] + (box[3] - box[1]) * (static_cast<double>(j) + 0.5) / kVisibilitySamples;
      Ray ray;
      calibration_.camera_ray(u, v, ray);
      double nearest_own = 1e300, nearest_other = 1e300;
      for (const Primitive& p : primitives) {
        double t = 0.0, c = 0.0;
        double& nearest = p.owner == owner ? nearest_own : nearest_other;
        if (intersect(p, ray, 0.0, nearest, t, c)) nearest = t;
      }
      if (nearest_own < 1e299) (nearest_own < nearest_other ? own : hidden) += 1;
    }
  }
  return own + hidden == 0 ? 1.0 : static_cast<double>(own) / static_cast<double>(own + hidden);
}

void Camera::label(const std::vector<AgentBox>& boxes, const std::vector<Primitive>& primitives,
                   const std::vector<int>& points_per_agent, std::vector<GtObject>& out) const {
  out.clear();
  for (const AgentBox& a : boxes) {
    double full[4];
    if (!image_box(primitives, a.agent_index, full)) continue;
    const double clipped[4] = {std::max(full[0], 0.0), std::max(full[1], 0.0),
                               std::min(full[2], static_cast<double>(kImageWidth - 1)),
                               std::min(full[3], static_cast<double>(kImageHeight - 1))};
    if (clipped[2] - clipped[0] < 1.0 || clipped[3] - clipped[1] < 1.0) continue;
    GtObject g;
    g.agent_index = a.agent_index;
    g.track_id = a.track_id;
    g.cls = a.cls;
    g.visible_fraction = visible_fraction(primitives, a.agent_index, clipped);
    if (g.visible_fraction <= 0.0) continue;  // fully hidden: the camera cannot label it
    const double full_area = (full[2] - full[0]) * (full[3] - full[1]);
    const double clipped_area = (clipped[2] - clipped[0]) * (clipped[3] - clipped[1]);
    g.truncated_fraction = full_area > 0.0 ? 1.0 - clipped_area / full_area : 0.0;
    g.truncation_level = truncation_level(g.truncated_fraction);
    g.occlusion_level = occlusion_level(g.visible_fraction);
    g.x1 = clipped[0];
    g.y1 = clipped[1];
    g.x2 = clipped[2];
    g.y2 = clipped[3];
    g.height = a.height;
    g.width = a.width;
    g.length = a.length;
    const double bottom[3] = {a.cx, a.cy, a.z_bottom};
    calibration_.velo_to_rect(bottom, g.location);
    g.rotation_y = wrap_angle(-a.yaw - kPi / 2.0);
    g.alpha = wrap_angle(g.rotation_y - det_atan2(g.location[0], g.location[2]));
    g.lidar_points = points_per_agent[static_cast<std::size_t>(a.agent_index)];
    out.push_back(g);
  }
}

}  // namespace otl::synth
