// KITTI-style 3D MOT evaluation; the rules are listed in mot_eval.hpp and, with their
// formulas, in docs/design/track.md ("Evaluation").
#include "mot_eval.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace otl::cli::mot {
namespace {

constexpr double kNoPair = 1e9;  ///< cost of a pair outside the gate

kitti::ObjectType class_type(EvalClass c) noexcept {
  switch (c) {
    case EvalClass::car:
      return kitti::ObjectType::car;
    case EvalClass::pedestrian:
      return kitti::ObjectType::pedestrian;
    case EvalClass::cyclist:
      break;
  }
  return kitti::ObjectType::cyclist;
}

/// The class the devkit evaluates alongside (never a miss, never a false positive).
bool is_neighbour(EvalClass c, kitti::ObjectType t) noexcept {
  return (c == EvalClass::car && t == kitti::ObjectType::van) ||
         (c == EvalClass::pedestrian && t == kitti::ObjectType::person_sitting);
}

bool is_loaded(EvalClass c, const kitti::Label& l) noexcept {
  return l.type == class_type(c) || is_neighbour(c, l.type);
}

/// One ground-truth object's evaluated frames: matched output id (-1 none) and ignore flag.
struct TrajectoryFrame {
  int output = -1;
  bool ignored = false;
};

/// The devkit's ID-switch and fragmentation rule over one trajectory (frames where the object
/// is labelled, in order).  An ignored frame breaks continuity (last id forgotten).
void count_switches(const std::vector<TrajectoryFrame>& g, std::size_t& ids, std::size_t& frag) {
  if (g.size() < 2) return;
  int last = g[0].output;
  std::size_t f = 1;
  for (; f < g.size(); ++f) {
    if (g[f].ignored) {
      last = -1;
      continue;
    }
    const int now = g[f].output;
    const int before = g[f - 1].output;
    if (last != now && last != -1 && now != -1 && before != -1) ++ids;
    if (f + 1 < g.size() && before != now && last != -1 && now != -1 && g[f + 1].output != -1) ++frag;
    if (now != -1) last = now;
  }
  const std::size_t end = g.size() - 1;
  if (g[end - 1].output != g[end].output && last != -1 && g[end].output != -1 && !g[end].ignored) ++frag;
}

std::map<int, double> mean_scores(const std::vector<FrameRecords>& frames, EvalClass cls) {
  std::map<int, std::pair<double, std::size_t>> sums;
  for (const FrameRecords& fr : frames) {
    for (const kitti::Label& o : fr.outputs) {
      if (!is_loaded(cls, o)) continue;
      auto& s = sums[o.track_id];
      s.first += static_cast<double>(o.score);
      ++s.second;
    }
  }
  std::map<int, double> means;
  for (const auto& kv : sums) means[kv.first] = kv.second.first / static_cast<double>(kv.second.second);
  return means;
}

double pair_cost(const kitti::Label& g, const kitti::Label& o, const EvalOptions& opt, double& similarity) {
  if (opt.matching == Matching::iou_3d) {
    similarity = iou_3d(g, o);
    return similarity >= opt.min_iou ? 1.0 - similarity : kNoPair;
  }
  similarity = centre_distance(g, o);
  return similarity <= opt.max_distance_m ? similarity : kNoPair;
}

bool in_dont_care(const kitti::Label& o, const std::vector<const kitti::Label*>& areas, double fraction) {
  const double area = static_cast<double>(o.box2.area());
  if (!(area > 0.0)) return false;
  for (const kitti::Label* d : areas) {
    if (static_cast<double>(otl::intersection(o.box2, d->box2).area()) / area > fraction) return true;
  }
  return false;
}

}  // namespace

const char* to_string(EvalClass c) noexcept {
  switch (c) {
    case EvalClass::car:
      return "car";
    case EvalClass::pedestrian:
      return "pedestrian";
    case EvalClass::cyclist:
      break;
  }
  return "cyclist";
}

bool parse_eval_class(const std::string& name, EvalClass& out) noexcept {
  for (EvalClass c : {EvalClass::car, EvalClass::pedestrian, EvalClass::cyclist}) {
    if (name == to_string(c)) {
      out = c;
      return true;
    }
  }
  return false;
}

double ClearMot::mota() const noexcept {
  if (gt == 0) return 0.0;
  return 1.0 - static_cast<double>(fn + fp + id_switches) / static_cast<double>(gt);
}

double ClearMot::motp() const noexcept { return tp == 0 ? 0.0 : similarity_sum / static_cast<double>(tp); }

double ClearMot::recall() const noexcept { return gt == 0 ? 0.0 : static_cast<double>(tp) / static_cast<double>(gt); }

double ClearMot::precision() const noexcept {
  return tp + fp == 0 ? 0.0 : static_cast<double>(tp) / static_cast<double>(tp + fp);
}

double ClearMot::smota() const noexcept {
  if (gt == 0 || !(smota_recall > 0.0)) return 0.0;
  const double n = static_cast<double>(gt);
  const double s = 1.0 - (static_cast<double>(id_switches + fp + fn) - (1.0 - smota_recall) * n) / (smota_recall * n);
  return std::min(1.0, std::max(0.0, s));
}

ClearMot evaluate(const std::vector<FrameRecords>& frames, const EvalOptions& opt) {
  ClearMot r;
  r.smota_recall = opt.smota_recall;
  const std::map<int, double> scores = mean_scores(frames, opt.cls);
  std::map<int, std::vector<TrajectoryFrame>> trajectories;
  std::map<int, int> last_match;  // CLEAR MOT mismatches
  std::set<int> output_ids;
  for (const FrameRecords& fr : frames) {
    ++r.frames;
    std::vector<const kitti::Label*> truth, areas, outputs;
    for (const kitti::Label& g : fr.truth) {
      if (g.dont_care()) {
        areas.push_back(&g);
      } else if (g.track_id >= 0 && is_loaded(opt.cls, g)) {
        truth.push_back(&g);
      }
    }
    for (const kitti::Label& o : fr.outputs) {
      if (!is_loaded(opt.cls, o) || scores.at(o.track_id) < opt.score_threshold) continue;
      outputs.push_back(&o);
      output_ids.insert(o.track_id);
    }
    r.outputs += outputs.size();
    const std::size_t nt = truth.size();
    const std::size_t no = outputs.size();
    std::vector<double> cost(nt * no), similarity(nt * no);
    for (std::size_t t = 0; t < nt; ++t) {
      for (std::size_t o = 0; o < no; ++o) cost[t * no + o] = pair_cost(*truth[t], *outputs[o], opt, similarity[t * no + o]);
    }
    std::vector<int> assignment;
    hungarian(cost, nt, no, assignment);
    std::vector<bool> output_matched(no, false);
    for (std::size_t t = 0; t < nt; ++t) {
      const kitti::Label& g = *truth[t];
      const int o = assignment[t];
      const bool matched = o >= 0 && cost[t * no + static_cast<std::size_t>(o)] < kNoPair;
      const bool ignored = is_neighbour(opt.cls, g.type) || static_cast<int>(g.truncated) > opt.max_truncation ||
                           g.occluded > opt.max_occlusion;
      TrajectoryFrame tf;
      tf.ignored = ignored;
      if (matched) {
        const kitti::Label& out = *outputs[static_cast<std::size_t>(o)];
        output_matched[static_cast<std::size_t>(o)] = true;
        tf.output = out.track_id;
        if (ignored) {
          ++r.ignored_outputs;
        } else {
          ++r.tp;
          r.similarity_sum += similarity[t * no + static_cast<std::size_t>(o)];
          r.tp_scores.push_back(scores.at(out.track_id));
          const auto last = last_match.find(g.track_id);
          if (last != last_match.end() && last->second != out.track_id) ++r.mismatches;
          last_match[g.track_id] = out.track_id;
        }
      } else if (!ignored) {
        ++r.fn;
      }
      if (ignored) ++r.ignored_gt;
      trajectories[g.track_id].push_back(tf);
    }
    for (std::size_t o = 0; o < no; ++o) {
      if (output_matched[o]) continue;
      const kitti::Label& out = *outputs[o];
      const bool ignored = is_neighbour(opt.cls, out.type) ||
                           static_cast<double>(std::fabs(out.box2.y2 - out.box2.y1)) <= opt.min_height_px ||
                           (opt.dont_care && in_dont_care(out, areas, opt.dont_care_fraction));
      if (ignored) {
        ++r.ignored_outputs;
      } else {
        ++r.fp;
        r.false_positive_records.emplace_back(fr.frame, out.track_id);
      }
    }
  }
  r.gt = r.tp + r.fn;
  r.output_ids = output_ids.size();
  for (const auto& kv : trajectories) {
    const std::vector<TrajectoryFrame>& g = kv.second;
    std::size_t evaluated = 0, tracked = 0;
    for (const TrajectoryFrame& f : g) {
      if (f.ignored) continue;
      ++evaluated;
      if (f.output != -1) ++tracked;
    }
    if (evaluated == 0) continue;
    ++r.trajectories;
    count_switches(g, r.id_switches, r.fragmentations);
    const double ratio = static_cast<double>(tracked) / static_cast<double>(evaluated);
    if (ratio > 0.8) {
      ++r.mostly_tracked;
    } else if (ratio < 0.2) {
      ++r.mostly_lost;
    } else {
      ++r.partly_tracked;
    }
  }
  return r;
}

void sweep_thresholds(std::vector<double> tp_scores, std::size_t gt, std::size_t recall_steps,
                      std::vector<double>& thresholds, std::vector<double>& recalls) {
  thresholds.clear();
  recalls.clear();
  if (gt == 0 || recall_steps == 0 || tp_scores.empty()) return;
  std::sort(tp_scores.begin(), tp_scores.end(), [](double a, double b) { return a > b; });
  for (std::size_t k = 1; k <= recall_steps; ++k) {
    const double r = static_cast<double>(k) / static_cast<double>(recall_steps);
    // The number of highest-scored true positives whose recall is nearest r (at least one).
    const auto n = static_cast<std::size_t>(std::max(1.0, std::floor(r * static_cast<double>(gt) + 0.5)));
    if (n > tp_scores.size()) break;  // recall r is not reached by any threshold
    thresholds.push_back(tp_scores[n - 1]);
    recalls.push_back(r);
  }
}

Sweep evaluate_sweep(const std::vector<FrameRecords>& frames, const EvalOptions& options, std::size_t recall_steps) {
  Sweep s;
  s.recall_steps = recall_steps;
  EvalOptions o = options;
  o.score_threshold = -std::numeric_limits<double>::infinity();
  o.smota_recall = 1.0;
  s.all = evaluate(frames, o);
  s.best = s.all;
  std::vector<double> thresholds, recalls;
  sweep_thresholds(s.all.tp_scores, s.all.gt, recall_steps, thresholds, recalls);
  double best_mota = 0.0;
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    o.score_threshold = thresholds[i];
    o.smota_recall = recalls[i];
    SweepPoint p{thresholds[i], recalls[i], evaluate(frames, o)};
    s.samota += p.counts.smota();
    s.amota += p.counts.mota();
    s.amotp += p.counts.motp();
    if (p.counts.mota() > best_mota) {
      best_mota = p.counts.mota();
      s.best = p.counts;
      s.best_threshold = p.threshold;
    }
    s.points.push_back(std::move(p));
  }
  const double l = recall_steps > 0 ? static_cast<double>(recall_steps) : 1.0;
  s.samota /= l;
  s.amota /= l;
  s.amotp /= l;
  return s;
}

void bev_corners(const kitti::Label& box, double xz[4][2]) noexcept {
  const double l = box.dimensions.z();
  const double w = box.dimensions.y();
  const double c = std::cos(box.rotation_y);
  const double s = std::sin(box.rotation_y);
  const double dx[4] = {l / 2, l / 2, -l / 2, -l / 2};
  const double dz[4] = {w / 2, -w / 2, -w / 2, w / 2};
  for (int i = 0; i < 4; ++i) {
    // Rotation about the camera y axis (KITTI devkit: x' = c x + s z, z' = -s x + c z).
    xz[i][0] = box.location.x() + c * dx[i] + s * dz[i];
    xz[i][1] = box.location.z() - s * dx[i] + c * dz[i];
  }
}

namespace {

double signed_area(const double (*p)[2], std::size_t n) noexcept {
  double a = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    a += p[i][0] * p[j][1] - p[j][0] * p[i][1];
  }
  return 0.5 * a;
}

}  // namespace

double convex_intersection_area(const double (*a)[2], std::size_t na, const double (*b)[2], std::size_t nb) noexcept {
  if (na < 3 || nb < 3) return 0.0;
  // Sutherland-Hodgman: clip a by every edge of the convex polygon b.  A polygon of n
  // vertices clipped by a half-plane has at most n + 1 vertices.
  constexpr std::size_t kMax = 16;
  if (na + nb > kMax) return 0.0;
  double poly[kMax][2], next[kMax][2];
  std::size_t n = na;
  for (std::size_t i = 0; i < na; ++i) {
    poly[i][0] = a[i][0];
    poly[i][1] = a[i][1];
  }
  const double orientation = signed_area(b, nb) >= 0.0 ? 1.0 : -1.0;
  for (std::size_t e = 0; e < nb && n > 0; ++e) {
    const double* p0 = b[e];
    const double* p1 = b[(e + 1) % nb];
    const auto side = [&](const double* q) {
      return orientation * ((p1[0] - p0[0]) * (q[1] - p0[1]) - (p1[1] - p0[1]) * (q[0] - p0[0]));
    };
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double* cur = poly[i];
      const double* nxt = poly[(i + 1) % n];
      const double sc = side(cur);
      const double sn = side(nxt);
      if (sc >= 0.0) {
        next[m][0] = cur[0];
        next[m][1] = cur[1];
        ++m;
      }
      if ((sc >= 0.0) != (sn >= 0.0)) {
        const double t = sc / (sc - sn);
        next[m][0] = cur[0] + t * (nxt[0] - cur[0]);
        next[m][1] = cur[1] + t * (nxt[1] - cur[1]);
        ++m;
      }
    }
    n = m;
    for (std::size_t i = 0; i < n; ++i) {
      poly[i][0] = next[i][0];
      poly[i][1] = next[i][1];
    }
  }
  return n < 3 ? 0.0 : std::fabs(signed_area(poly, n));
}

double iou_3d(const kitti::Label& a, const kitti::Label& b) noexcept {
  double pa[4][2], pb[4][2];
  bev_corners(a, pa);
  bev_corners(b, pb);
  const double bev = convex_intersection_area(pa, 4, pb, 4);
  // Camera y points down; location is the bottom centre, the box spans [y - h, y].
  const double top = std::max(a.location.y() - a.dimensions.x(), b.location.y() - b.dimensions.x());
  const double bottom = std::min(a.location.y(), b.location.y());
  const double inter = bev * std::max(0.0, bottom - top);
  const double va = a.dimensions.x() * a.dimensions.y() * a.dimensions.z();
  const double vb = b.dimensions.x() * b.dimensions.y() * b.dimensions.z();
  const double uni = va + vb - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

double centre_distance(const kitti::Label& a, const kitti::Label& b) noexcept {
  return std::hypot(a.location.x() - b.location.x(), a.location.z() - b.location.z());
}

void hungarian(const std::vector<double>& cost, std::size_t rows, std::size_t cols, std::vector<int>& assignment) {
  assignment.assign(rows, -1);
  if (rows == 0 || cols == 0) return;
  // Shortest augmenting paths with potentials (O(n^2 m)), n = min(rows, cols) on the rows.
  const bool transposed = rows > cols;
  const std::size_t n = transposed ? cols : rows;
  const std::size_t m = transposed ? rows : cols;
  const auto a = [&](std::size_t i, std::size_t j) { return transposed ? cost[(j - 1) * cols + (i - 1)] : cost[(i - 1) * cols + (j - 1)]; };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<std::size_t> p(m + 1, 0), way(m + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<bool> used(m + 1, false);
    do {
      used[j0] = true;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0, j) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (std::size_t j = 1; j <= m; ++j) {
    if (p[j] == 0) continue;
    if (transposed) {
      assignment[j - 1] = static_cast<int>(p[j] - 1);
    } else {
      assignment[p[j] - 1] = static_cast<int>(j - 1);
    }
  }
}

}  // namespace otl::cli::mot
