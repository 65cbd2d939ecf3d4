#include "ab3dmot_baseline.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>

#include "mot_eval.hpp"

namespace otl::cli::ab3dmot {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) noexcept { return std::remainder(a, 2.0 * kPi); }

/// A box in double: centre, size (l, w, h), yaw.
struct Box {
  double c[3], size[3], yaw;
  explicit Box(const otl::Box3& b)
      : c{static_cast<double>(b.center.x()), static_cast<double>(b.center.y()), static_cast<double>(b.center.z())},
        size{static_cast<double>(b.size.x()), static_cast<double>(b.size.y()), static_cast<double>(b.size.z())},
        yaw(static_cast<double>(b.yaw_rad)) {}
  double bottom() const noexcept { return c[2] - 0.5 * size[2]; }
  double top() const noexcept { return c[2] + 0.5 * size[2]; }
  double volume() const noexcept { return size[0] * size[1] * size[2]; }
};

/// Bird's-eye corners of a box, counter-clockwise.
void bev_rectangle(const Box& b, double out[4][2]) noexcept {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double hl = 0.5 * b.size[0], hw = 0.5 * b.size[1];
  const double corner[4][2] = {{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}};
  for (int i = 0; i < 4; ++i) {
    out[i][0] = b.c[0] + c * corner[i][0] - s * corner[i][1];
    out[i][1] = b.c[1] + s * corner[i][0] + c * corner[i][1];
  }
}

using Point = std::array<double, 2>;

double cross(const Point& o, const Point& a, const Point& b) noexcept {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/// Area of the convex hull of n <= 8 points (Andrew's monotone chain).
double hull_area(Point* pts, std::size_t n) noexcept {
  std::sort(pts, pts + n);
  Point hull[17];
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  double area = 0.0;
  for (std::size_t i = 0; i + 1 < k; ++i) area += hull[i][0] * hull[i + 1][1] - hull[i + 1][0] * hull[i][1];
  return 0.5 * std::fabs(area);
}

}  // namespace

double giou_3d(const otl::Box3& box_a, const otl::Box3& box_b) noexcept {
  const Box a(box_a), b(box_b);
  double ra[4][2], rb[4][2];
  bev_rectangle(a, ra);
  bev_rectangle(b, rb);
  const double inter_area = mot::convex_intersection_area(ra, 4, rb, 4);
  const double overlap_h = std::max(0.0, std::min(a.top(), b.top()) - std::max(a.bottom(), b.bottom()));
  const double union_h = std::max(a.top(), b.top()) - std::min(a.bottom(), b.bottom());
  const double inter = inter_area * overlap_h;
  const double uni = a.volume() + b.volume() - inter;
  Point pts[8];
  for (int i = 0; i < 4; ++i) {
    pts[i] = {ra[i][0], ra[i][1]};
    pts[i + 4] = {rb[i][0], rb[i][1]};
  }
  const double enclosing = hull_area(pts, 8) * union_h;
  if (!(uni > 0.0) || !(enclosing > 0.0)) return -1.0;
  return inter / uni - (enclosing - uni) / enclosing;
}

otl::Box3 Tracker::box_of(const State& x) noexcept {
  otl::Box3 b;
  b.size = otl::Vec3f(static_cast<float>(x[4]), static_cast<float>(x[5]), static_cast<float>(x[6]));
  b.center = otl::Vec3f(static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2] + 0.5 * x[6]));
  b.yaw_rad = static_cast<float>(x[3]);
  return b;
}

namespace {

/// Measurement (x, y, z of the box bottom, theta, l, w, h) of a detection, as AB3DMOT's
/// KITTI boxes (location = bottom centre).
Eigen::Matrix<double, 7, 1> measurement_of(const otl::Box3& b) {
  const Box d(b);
  Eigen::Matrix<double, 7, 1> z;
  z << d.c[0], d.c[1], d.bottom(), wrap(d.yaw), d.size[0], d.size[1], d.size[2];
  return z;
}

}  // namespace

Tracker::Track Tracker::birth(const Detection& d) {
  Track t;
  t.x.setZero();
  t.x.head<7>() = measurement_of(d.box);
  t.p = Covariance::Identity() * config_.initial_var;
  t.p.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * config_.initial_velocity_var;
  t.id = next_id_++;
  t.score = d.score;
  return t;
}

void Tracker::predict(Track& t) const {
  Covariance f = Covariance::Identity();
  f(0, 7) = f(1, 8) = f(2, 9) = 1.0;  // one frame
  Covariance q = Covariance::Identity() * config_.process_var;
  q.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * config_.process_velocity_var;
  t.x = f * t.x;
  t.x[3] = wrap(t.x[3]);
  t.p = f * t.p * f.transpose() + q;
  t.time_since_update += 1;
}

void Tracker::update(Track& t, const Detection& d) const {
  Eigen::Matrix<double, 7, 1> z = measurement_of(d.box);
  // Orientation correction: a box heading is ambiguous by pi; the track's heading is turned
  // by pi when it is more than 90 deg from the detection's, then placed within pi of it so
  // that the innovation is the acute angle between them.
  double& theta = t.x[3];
  if (std::fabs(wrap(z[3] - theta)) > 0.5 * kPi) theta = wrap(theta + kPi);
  theta = z[3] - wrap(z[3] - theta);
  Eigen::Matrix<double, 7, 10> h = Eigen::Matrix<double, 7, 10>::Zero();
  h.leftCols<7>().setIdentity();
  const Eigen::Matrix<double, 7, 7> s =
      h * t.p * h.transpose() + Eigen::Matrix<double, 7, 7>::Identity() * config_.measurement_var;
  const Eigen::Matrix<double, 10, 7> k = t.p * h.transpose() * s.inverse();
  t.x += k * (z - h * t.x);
  t.x[3] = wrap(t.x[3]);
  const Covariance ikh = Covariance::Identity() - k * h;  // Joseph form
  t.p = ikh * t.p * ikh.transpose() +
        k * (Eigen::Matrix<double, 7, 7>::Identity() * config_.measurement_var) * k.transpose();
  t.time_since_update = 0;
  t.hits += 1;
  t.score = d.score;
}

void Tracker::step(const std::vector<Detection>& detections, std::vector<Output>& outputs) {
  ++frame_count_;
  for (Track& t : tracks_) predict(t);
  const std::size_t nd = detections.size(), nt = tracks_.size();
  std::vector<double> cost(nd * nt);
  for (std::size_t i = 0; i < nd; ++i) {
    for (std::size_t j = 0; j < nt; ++j) cost[i * nt + j] = -giou_3d(detections[i].box, box_of(tracks_[j].x));
  }
  std::vector<int> assignment;
  mot::hungarian(cost, nd, nt, assignment);
  std::vector<bool> detection_used(nd, false);
  for (std::size_t i = 0; i < nd; ++i) {
    const int j = assignment[i];
    if (j < 0 || -cost[i * nt + static_cast<std::size_t>(j)] < config_.giou_threshold) continue;
    update(tracks_[static_cast<std::size_t>(j)], detections[i]);
    detection_used[i] = true;
  }
  for (std::size_t i = 0; i < nd; ++i) {
    if (!detection_used[i]) tracks_.push_back(birth(detections[i]));
  }
  outputs.clear();
  for (const Track& t : tracks_) {
    if (t.time_since_update < config_.max_age && (t.hits >= config_.min_hits || frame_count_ <= config_.min_hits)) {
      outputs.push_back(Output{t.id, box_of(t.x), t.score});
    }
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return t.time_since_update >= config_.max_age; }),
                tracks_.end());
}

}  // namespace otl::cli::ab3dmot
