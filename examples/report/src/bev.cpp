#include "otl/report/bev.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <stb_easy_font.h>

#include "otl/posix/file.hpp"

namespace otl::report {

Rgb class_colour(std::uint32_t class_id) noexcept {
  switch (class_id) {
    case kCar: return Rgb{70, 140, 255};
    case kPedestrian: return Rgb{240, 70, 70};
    case kCyclist: return Rgb{60, 210, 90};
    default: return Rgb{230, 200, 60};
  }
}

namespace {

constexpr Rgb kUnclassified{150, 150, 150};
constexpr Rgb kFovColour{200, 200, 255};
constexpr Rgb kRingColour{45, 45, 55};
constexpr Rgb kTextColour{235, 235, 235};
constexpr Rgb kRingLabelColour{120, 120, 140};
constexpr float kPseudoLabelFillAlpha = 0.45F;
constexpr float kTrailAlphaOldest = 0.3F;

bool finite(float v) noexcept { return std::isfinite(v); }

std::uint8_t grey_level(float fraction) noexcept {
  const float f = std::min(1.0F, std::max(0.0F, finite(fraction) ? fraction : 0.0F));
  return static_cast<std::uint8_t>(60.0F + 195.0F * f);
}

/// Liang-Barsky: clips the segment a-b to [lo, hi] in both coordinates; false if nothing is left.
bool clip_segment(Vec2f& a, Vec2f& b, float lo_x, float lo_y, float hi_x, float hi_y) noexcept {
  float t0 = 0.0F;
  float t1 = 1.0F;
  const Vec2f d = b - a;
  const float p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const float q[4] = {a.x() - lo_x, hi_x - a.x(), a.y() - lo_y, hi_y - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0F) {
      if (q[i] < 0.0F) return false;
      continue;
    }
    const float t = q[i] / p[i];
    if (p[i] < 0.0F) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const Vec2f start = a;
  a = start + t0 * d;
  b = start + t1 * d;
  return true;
}

/// floor(v) limited to [0, size - 1] (never casts an out-of-range float).
int clamp_to_pixel(float v, std::uint32_t size) noexcept {
  const float limited = std::min(static_cast<float>(size) - 1.0F, std::max(0.0F, std::floor(v)));
  return static_cast<int>(limited);
}

}  // namespace

Status BevConfig::validate() const noexcept {
  const bool sizes = width_px >= 16 && width_px <= 8192 && height_px >= 16 && height_px <= 8192;
  const bool numbers = finite(metres_per_px) && metres_per_px > 0.0F && finite(ego_col_px) && finite(ego_row_px) &&
                       finite(height_min_m) && finite(height_max_m) && height_min_m < height_max_m &&
                       finite(range_ring_step_m) &&
                       (range_ring_step_m == 0.0F || range_ring_step_m >= 2.0F * metres_per_px);
  return sizes && numbers && text_scale >= 1 && text_scale <= 8 ? Status::ok : Status::invalid_config;
}

Status BevImage::init(const BevConfig& config) {
  const Status s = config.validate();
  if (s != Status::ok) return s;
  config_ = config;
  rgb_.assign(std::size_t{config.width_px} * config.height_px * 3U, 0);
  fill(kBevBackground);
  return Status::ok;
}

Vec2f BevImage::to_pixel_f(float x_m, float y_m) const noexcept {
  return Vec2f(config_.ego_col_px - y_m / config_.metres_per_px, config_.ego_row_px - x_m / config_.metres_per_px);
}

bool BevImage::to_pixel(float x_m, float y_m, int& col, int& row) const noexcept {
  const Vec2f p = to_pixel_f(x_m, y_m);
  if (!finite(p.x()) || !finite(p.y())) return false;
  const float c = std::floor(p.x());
  const float r = std::floor(p.y());
  if (c < 0.0F || r < 0.0F || c >= static_cast<float>(width()) || r >= static_cast<float>(height())) return false;
  col = static_cast<int>(c);
  row = static_cast<int>(r);
  return true;
}

Rgb BevImage::pixel(int col, int row) const noexcept {
  if (col < 0 || row < 0 || col >= static_cast<int>(width()) || row >= static_cast<int>(height())) {
    return kBevBackground;
  }
  const std::size_t i = (static_cast<std::size_t>(row) * width() + static_cast<std::size_t>(col)) * 3U;
  return Rgb{rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void BevImage::set_pixel(int col, int row, Rgb c) noexcept {
  if (col < 0 || row < 0 || col >= static_cast<int>(width()) || row >= static_cast<int>(height())) return;
  const std::size_t i = (static_cast<std::size_t>(row) * width() + static_cast<std::size_t>(col)) * 3U;
  rgb_[i] = c.r;
  rgb_[i + 1] = c.g;
  rgb_[i + 2] = c.b;
}

void BevImage::blend_pixel(int col, int row, Rgb c, float alpha) noexcept {
  const Rgb old = pixel(col, row);
  const auto mix = [alpha](std::uint8_t from, std::uint8_t to) {
    return static_cast<std::uint8_t>(std::lround(static_cast<float>(from) + alpha * (static_cast<float>(to) - static_cast<float>(from))));
  };
  set_pixel(col, row, Rgb{mix(old.r, c.r), mix(old.g, c.g), mix(old.b, c.b)});
}

void BevImage::fill(Rgb c) noexcept {
  reserved_.clear();
  hidden_labels_ = 0;
  for (std::size_t i = 0; i + 2 < rgb_.size(); i += 3) {
    rgb_[i] = c.r;
    rgb_[i + 1] = c.g;
    rgb_[i + 2] = c.b;
  }
}

void BevImage::fill_rect(int col, int row, int w, int h, Rgb c, float alpha) noexcept {
  const int c0 = std::max(col, 0);
  const int r0 = std::max(row, 0);
  const int c1 = std::min(col + w, static_cast<int>(width()));
  const int r1 = std::min(row + h, static_cast<int>(height()));
  for (int r = r0; r < r1; ++r) {
    for (int k = c0; k < c1; ++k) {
      if (alpha >= 1.0F) {
        set_pixel(k, r, c);
      } else {
        blend_pixel(k, r, c, alpha);
      }
    }
  }
}

void BevImage::draw_line_px(Vec2f from, Vec2f to, Rgb c) noexcept {
  if (!from.allFinite() || !to.allFinite()) return;
  if (!clip_segment(from, to, 0.0F, 0.0F, static_cast<float>(width()) - 0.001F, static_cast<float>(height()) - 0.001F)) {
    return;
  }
  const Vec2f d = to - from;
  const int steps = static_cast<int>(std::ceil(std::max(std::fabs(d.x()), std::fabs(d.y()))));
  for (int i = 0; i <= steps; ++i) {
    const float t = steps == 0 ? 0.0F : static_cast<float>(i) / static_cast<float>(steps);
    const Vec2f p = from + t * d;
    set_pixel(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), c);
  }
}

void BevImage::draw_line_m(Vec2f from_m, Vec2f to_m, Rgb c) noexcept {
  draw_line_px(to_pixel_f(from_m.x(), from_m.y()), to_pixel_f(to_m.x(), to_m.y()), c);
}

void BevImage::draw_dashed_line_px(Vec2f from, Vec2f to, Rgb c, float dash_px, float gap_px) noexcept {
  if (!from.allFinite() || !to.allFinite() || !(dash_px > 0.0F) || !(gap_px >= 0.0F)) return;
  if (!clip_segment(from, to, 0.0F, 0.0F, static_cast<float>(width()) - 0.001F, static_cast<float>(height()) - 0.001F)) {
    return;
  }
  const Vec2f d = to - from;
  const float length = d.norm();
  if (!(length > 0.0F)) {
    set_pixel(static_cast<int>(std::floor(from.x())), static_cast<int>(std::floor(from.y())), c);
    return;
  }
  const int steps = static_cast<int>(std::ceil(length));
  const float period = dash_px + gap_px;
  for (int i = 0; i <= steps; ++i) {
    const float along = static_cast<float>(i);
    if (std::fmod(along, period) >= dash_px) continue;
    const Vec2f p = from + (std::min(along, length) / length) * d;
    set_pixel(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), c);
  }
}

// ---- text ----------------------------------------------------------------------------------

int BevImage::draw_text(int col, int row, const std::string& text, Rgb c) {
  // stb_easy_font wants a mutable char* and emits axis-aligned quads (4 vertices of
  // x, y, z floats + 4 colour bytes) in font units; each quad becomes a filled rectangle.
  std::vector<char> chars(text.begin(), text.end());
  chars.push_back('\0');
  std::vector<char> vertices(300 * chars.size() + 64);
  const int quads = stb_easy_font_print(0.0F, 0.0F, chars.data(), nullptr, vertices.data(), static_cast<int>(vertices.size()));
  const int scale = static_cast<int>(config_.text_scale);
  constexpr std::size_t kVertexBytes = 16;
  for (int q = 0; q < quads; ++q) {
    float x[4];
    float y[4];
    for (int v = 0; v < 4; ++v) {
      const std::size_t at = (static_cast<std::size_t>(q) * 4U + static_cast<std::size_t>(v)) * kVertexBytes;
      std::copy_n(vertices.data() + at, sizeof(float), reinterpret_cast<char*>(&x[v]));
      std::copy_n(vertices.data() + at + sizeof(float), sizeof(float), reinterpret_cast<char*>(&y[v]));
    }
    const float x0 = std::min({x[0], x[1], x[2], x[3]});
    const float x1 = std::max({x[0], x[1], x[2], x[3]});
    const float y0 = std::min({y[0], y[1], y[2], y[3]});
    const float y1 = std::max({y[0], y[1], y[2], y[3]});
    const int left = col + static_cast<int>(std::lround(x0 * static_cast<float>(scale)));
    const int top = row + static_cast<int>(std::lround(y0 * static_cast<float>(scale)));
    fill_rect(left, top, static_cast<int>(std::lround((x1 - x0) * static_cast<float>(scale))),
              static_cast<int>(std::lround((y1 - y0) * static_cast<float>(scale))), c);
  }
  return text_width(text);
}

int BevImage::text_width(const std::string& text) const {
  std::vector<char> chars(text.begin(), text.end());
  chars.push_back('\0');
  return stb_easy_font_width(chars.data()) * static_cast<int>(config_.text_scale);
}

int BevImage::text_height() const noexcept { return 8 * static_cast<int>(config_.text_scale); }

void BevImage::reserve(const PixelRect& rect) { reserved_.push_back(rect); }

bool BevImage::free_for_text(const PixelRect& rect) const noexcept {
  if (rect.col < 0 || rect.row < 0 || rect.col + rect.width > static_cast<int>(width()) ||
      rect.row + rect.height > static_cast<int>(height())) {
    return false;
  }
  for (const PixelRect& taken : reserved_) {
    if (taken.overlaps(rect)) return false;
  }
  return true;
}

bool BevImage::place_label(Vec2f anchor, const std::string& text, Rgb c) {
  if (!anchor.allFinite() || std::fabs(anchor.x()) > 1e6F || std::fabs(anchor.y()) > 1e6F) {
    ++hidden_labels_;
    return false;
  }
  const int w = text_width(text);
  const int h = text_height();
  const int ax = static_cast<int>(std::floor(anchor.x()));
  const int ay = static_cast<int>(std::floor(anchor.y()));
  // (column, row) offsets of the text's top-left corner; near ones first, then further out.
  for (const int reach : {4, 4 + h}) {
    const int near_offsets[6][2] = {{reach, -h - reach / 2},     {reach, reach / 2},
                                    {-reach - w, -h - reach / 2}, {-reach - w, reach / 2},
                                    {-w / 2, -h - reach},         {-w / 2, reach}};
    for (const auto& o : near_offsets) {
      // One pixel of margin keeps neighbouring labels readable.
      const PixelRect rect{ax + o[0] - 1, ay + o[1] - 1, w + 2, h + 2};
      if (!free_for_text(rect)) continue;
      if (reach > 4) {  // a leader line from the marker to the label's nearest corner
        const float cx = static_cast<float>(o[0] < 0 ? ax + o[0] + w : ax + o[0]);
        const float cy = static_cast<float>(o[1] < 0 ? ay + o[1] + h : ay + o[1]);
        draw_line_px(anchor, Vec2f(cx, cy), c);
      }
      draw_text(ax + o[0], ay + o[1], text, c);
      reserve(rect);
      return true;
    }
  }
  ++hidden_labels_;
  return false;
}

// ---- frame content ---------------------------------------------------------------------------

void BevImage::draw_points(PointView points) noexcept {
  const float span = config_.height_max_m - config_.height_min_m;
  for (const PointXYZI& p : points) {
    int col = 0;
    int row = 0;
    if (!is_finite(p) || !to_pixel(p.x, p.y, col, row)) continue;
    const float fraction = config_.shade == PointShade::intensity ? p.intensity : (p.z - config_.height_min_m) / span;
    const std::uint8_t g = std::max(grey_level(fraction), pixel(col, row).r);  // brightest return wins
    set_pixel(col, row, Rgb{g, g, g});
  }
}

void BevImage::fill_convex_polygon(const Vec2f* corners, int count, Rgb c, float alpha) noexcept {
  float lo_x = corners[0].x();
  float hi_x = lo_x;
  float lo_y = corners[0].y();
  float hi_y = lo_y;
  for (int i = 1; i < count; ++i) {
    lo_x = std::min(lo_x, corners[i].x());
    hi_x = std::max(hi_x, corners[i].x());
    lo_y = std::min(lo_y, corners[i].y());
    hi_y = std::max(hi_y, corners[i].y());
  }
  const int c0 = clamp_to_pixel(lo_x, width());
  const int c1 = clamp_to_pixel(hi_x, width());
  const int r0 = clamp_to_pixel(lo_y, height());
  const int r1 = clamp_to_pixel(hi_y, height());
  for (int r = r0; r <= r1; ++r) {
    for (int k = c0; k <= c1; ++k) {
      const Vec2f p(static_cast<float>(k) + 0.5F, static_cast<float>(r) + 0.5F);
      bool has_positive = false;
      bool has_negative = false;
      for (int i = 0; i < count; ++i) {
        const Vec2f a = corners[i];
        const Vec2f b = corners[(i + 1) % count];
        const float cross = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
        has_positive = has_positive || cross > 0.0F;
        has_negative = has_negative || cross < 0.0F;
      }
      if (!(has_positive && has_negative)) blend_pixel(k, r, c, alpha);
    }
  }
}

void BevImage::box_ring(const Box3& box, Vec2f ring[4]) const noexcept {
  Vec3f corners3[8];
  box.corners(corners3);
  // Bottom face in drawing order: (-l,-w), (+l,-w), (+l,+w), (-l,+w).
  const int order[4] = {0, 1, 3, 2};
  for (int i = 0; i < 4; ++i) ring[i] = to_pixel_f(corners3[order[i]].x(), corners3[order[i]].y());
}

void BevImage::draw_truth_box(const BevBox& b) noexcept {
  if (!b.box.center.allFinite() || !b.box.size.allFinite() || !finite(b.box.yaw_rad)) return;
  Vec2f ring[4];
  box_ring(b.box, ring);
  const Rgb outline = class_colour(b.predicted_class);  // kUnlabelled: the "unknown" yellow
  for (int i = 0; i < 4; ++i) draw_dashed_line_px(ring[i], ring[(i + 1) % 4], outline, 3.0F, 3.0F);
}

void BevImage::draw_box(const BevBox& b) noexcept {
  if (!b.box.center.allFinite() || !b.box.size.allFinite() || !finite(b.box.yaw_rad)) return;
  Vec2f ring[4];
  box_ring(b.box, ring);
  // A box a few metres across stays small in pixels; a hostile one is clipped to the image.
  if (b.pseudo_label != kUnlabelled) fill_convex_polygon(ring, 4, class_colour(b.pseudo_label), kPseudoLabelFillAlpha);
  const Rgb outline = b.predicted_class == kUnlabelled ? kUnclassified : class_colour(b.predicted_class);
  for (int i = 0; i < 4; ++i) draw_line_px(ring[i], ring[(i + 1) % 4], outline);
  // Heading tick: centre to the middle of the front edge.
  draw_line_px(to_pixel_f(b.box.center.x(), b.box.center.y()), 0.5F * (ring[1] + ring[2]), outline);
}

void BevImage::draw_track(const BevTrack& t) {
  if (t.trail_m.empty()) return;
  const Rgb c = t.class_id == kUnlabelled ? kUnclassified : class_colour(t.class_id);
  const std::size_t n = t.trail_m.size();
  for (std::size_t i = 1; i < n; ++i) {
    // Older segments fade towards the background.
    const float age = static_cast<float>(n - 1 - i) / static_cast<float>(n);
    const float alpha = 1.0F - (1.0F - kTrailAlphaOldest) * age;
    const auto fade = [alpha](std::uint8_t from, std::uint8_t to) {
      return static_cast<std::uint8_t>(static_cast<float>(from) + alpha * (static_cast<float>(to) - static_cast<float>(from)));
    };
    const Rgb faded{fade(kBevBackground.r, c.r), fade(kBevBackground.g, c.g), fade(kBevBackground.b, c.b)};
    draw_line_m(t.trail_m[i - 1], t.trail_m[i], faded);
  }
  const Vec2f now = to_pixel_f(t.trail_m.back().x(), t.trail_m.back().y());
  if (!now.allFinite() || std::fabs(now.x()) > 1e6F || std::fabs(now.y()) > 1e6F) return;
  fill_rect(static_cast<int>(now.x()) - 2, static_cast<int>(now.y()) - 2, 5, 5, c);
  place_label(now, std::to_string(t.id), c);
}

void BevImage::draw_fov(float left_yaw_rad, float right_yaw_rad) noexcept {
  // Long enough to leave the image from any ego position inside it.
  const float reach_m = static_cast<float>(width() + height()) * config_.metres_per_px * 2.0F;
  for (const float yaw : {left_yaw_rad, right_yaw_rad}) {
    if (!finite(yaw)) continue;
    draw_line_m(Vec2f::Zero(), Vec2f(reach_m * std::cos(yaw), reach_m * std::sin(yaw)), kFovColour);
  }
}

void BevImage::draw_range_rings() noexcept {
  if (config_.range_ring_step_m <= 0.0F) return;
  const float diagonal_m = std::hypot(static_cast<float>(width()), static_cast<float>(height())) * config_.metres_per_px;
  const float far_m = diagonal_m + std::hypot(config_.ego_col_px, config_.ego_row_px) * config_.metres_per_px;
  for (float r_m = config_.range_ring_step_m; r_m <= far_m; r_m += config_.range_ring_step_m) {
    const float r_px = r_m / config_.metres_per_px;
    const int steps = std::max(16, static_cast<int>(std::ceil(6.2832F * r_px)));
    for (int i = 0; i < steps; ++i) {
      const float a = 6.2831853F * static_cast<float>(i) / static_cast<float>(steps);
      set_pixel(static_cast<int>(std::floor(config_.ego_col_px + r_px * std::cos(a))),
                static_cast<int>(std::floor(config_.ego_row_px + r_px * std::sin(a))), kRingColour);
    }
  }
}

void BevImage::draw_range_ring_labels() {
  if (config_.range_ring_step_m <= 0.0F) return;
  // Up and to the right at 30 degrees from straight ahead: rarely where the road is.
  const float dir_col = 0.5F;
  const float dir_row = -0.8660254F;
  const float far_m = std::hypot(static_cast<float>(width()), static_cast<float>(height())) * config_.metres_per_px;
  for (float r_m = config_.range_ring_step_m; r_m <= far_m; r_m += config_.range_ring_step_m) {
    const float r_px = r_m / config_.metres_per_px;
    char text[32];
    std::snprintf(text, sizeof text, "%g m", static_cast<double>(r_m));
    const int col = static_cast<int>(std::floor(config_.ego_col_px + r_px * dir_col)) + 3;
    const int row = static_cast<int>(std::floor(config_.ego_row_px + r_px * dir_row)) - text_height() / 2;
    const PixelRect rect{col - 1, row - 1, text_width(text) + 2, text_height() + 2};
    if (!free_for_text(rect)) continue;
    fill_rect(rect.col, rect.row, rect.width, rect.height, kBevBackground, 0.7F);
    draw_text(col, row, text, kRingLabelColour);
    reserve(rect);
  }
}

void BevImage::draw_ego() noexcept {
  const Box3 ego{Vec3f::Zero(), Vec3f(4.0F, 1.8F, 1.5F), 0.0F};  // a car-sized marker, heading +x
  BevBox marker;
  marker.box = ego;
  marker.predicted_class = kUnlabelled;
  draw_box(marker);
}

namespace {

struct LegendEntry {
  Rgb colour;
  const char* text;
};
constexpr std::size_t kLegendEntryCount = 6;
const LegendEntry* legend_entries() {
  static const LegendEntry entries[kLegendEntryCount] = {{class_colour(kCar), "car"},
                                                          {class_colour(kPedestrian), "pedestrian"},
                                                          {class_colour(kCyclist), "cyclist"},
                                                          {class_colour(kUnlabelled), "unknown"},
                                                          {kUnclassified, "not classified"},
                                                          {kFovColour, "camera field of view"}};
  return entries;
}
const char* const kLegendNotes[] = {"solid outline: predicted class", "dashed outline: ground truth",
                                    "fill: camera pseudo-label", "square + id: track, line: trail",
                                    "rings: range from the sensor"};
constexpr int kLegendRows = static_cast<int>(kLegendEntryCount + sizeof kLegendNotes / sizeof kLegendNotes[0]);
constexpr int kLegendLeft = 8;
constexpr int kLegendTop = 8;

}  // namespace

PixelRect BevImage::legend_rect() const {
  int widest = 0;
  for (std::size_t i = 0; i < kLegendEntryCount; ++i) {
    const LegendEntry& e = legend_entries()[i];
    widest = std::max(widest, text_height() + 6 + text_width(e.text));
  }
  for (const char* note : kLegendNotes) widest = std::max(widest, text_width(note));
  return PixelRect{kLegendLeft - 4, kLegendTop - 4, widest + 12, kLegendRows * (text_height() + 4) + 8};
}

void BevImage::draw_legend() {
  const int line = text_height() + 4;
  const int swatch = text_height();
  const PixelRect box = legend_rect();
  fill_rect(box.col, box.row, box.width, box.height, Rgb{0, 0, 0}, 0.6F);
  int row = kLegendTop;
  for (std::size_t i = 0; i < kLegendEntryCount; ++i) {
    const LegendEntry& e = legend_entries()[i];
    fill_rect(kLegendLeft, row, swatch, swatch, e.colour);
    draw_text(kLegendLeft + swatch + 6, row, e.text, kTextColour);
    row += line;
  }
  for (const char* note : kLegendNotes) {
    draw_text(kLegendLeft, row, note, kTextColour);
    row += line;
  }
}

float BevImage::scale_bar_m() const noexcept {
  const float wanted_m = static_cast<float>(width()) * config_.metres_per_px / 8.0F;
  const float magnitude = std::pow(10.0F, std::floor(std::log10(wanted_m)));
  float bar = magnitude;
  for (const float m : {1.0F, 2.0F, 5.0F, 10.0F}) {
    if (m * magnitude <= wanted_m * 1.5F) bar = m * magnitude;
  }
  return bar;
}

namespace {

std::string metres_text(float m) {
  char text[32];
  std::snprintf(text, sizeof text, "%g m", static_cast<double>(m));
  return text;
}

}  // namespace

PixelRect BevImage::scale_bar_rect() const {
  const int bar_px = static_cast<int>(std::lround(scale_bar_m() / config_.metres_per_px));
  const int w = std::max(bar_px, text_width(metres_text(scale_bar_m()))) + 16;
  const int h = text_height() + 20;
  return PixelRect{static_cast<int>(width()) - w - 4, static_cast<int>(height()) - h - 4, w, h};
}

void BevImage::draw_scale_bar() {
  const PixelRect box = scale_bar_rect();
  fill_rect(box.col, box.row, box.width, box.height, Rgb{0, 0, 0}, 0.6F);
  const int bar_px = static_cast<int>(std::lround(scale_bar_m() / config_.metres_per_px));
  const int left = box.col + (box.width - bar_px) / 2;
  const int y = box.row + box.height - 8;
  fill_rect(left, y, bar_px, 2, kTextColour);
  fill_rect(left, y - 5, 2, 7, kTextColour);
  fill_rect(left + bar_px - 2, y - 5, 2, 7, kTextColour);
  const std::string label = metres_text(scale_bar_m());
  draw_text(box.col + (box.width - text_width(label)) / 2, box.row + 4, label, kTextColour);
}

namespace {

/// The longest text the caption may gain ("  9999 ids not shown (no room)").
constexpr const char* kHiddenSuffixRoom = "  9999 ids not shown (no room)";

}  // namespace

PixelRect BevImage::caption_rect(const std::string& caption) const {
  const int row = static_cast<int>(height()) - text_height() - 8;
  return PixelRect{4, row - 4, text_width(caption + kHiddenSuffixRoom) + 8, text_height() + 8};
}

void BevImage::draw_caption(const std::string& caption) {
  std::string text = caption;
  if (hidden_labels_ > 0) {
    text += "  " + std::to_string(std::min<std::size_t>(hidden_labels_, 9999)) + " ids not shown (no room)";
  }
  if (text.empty()) return;
  const int row = static_cast<int>(height()) - text_height() - 8;
  fill_rect(4, row - 4, text_width(text) + 8, text_height() + 8, Rgb{0, 0, 0}, 0.6F);
  draw_text(8, row, text, kTextColour);
}

bool BevImage::encode_png(std::vector<std::uint8_t>& out) const {
  return encode_png_rgb(rgb_.data(), width(), height(), out);
}

bool BevImage::write_png(const std::string& path, std::string& error) const {
  std::vector<std::uint8_t> png;
  if (rgb_.empty() || !encode_png(png)) {
    error = path + ": PNG encoding failed" + (rgb_.empty() ? " (image not initialised)" : "");
    return false;
  }
  return posix::write_file_atomic(path, png.data(), png.size(), error);
}

void render(const BevFrame& frame, BevImage& image) {
  image.fill(kBevBackground);
  // Text areas first, so no track id is written under them.
  image.reserve(image.legend_rect());
  image.reserve(image.scale_bar_rect());
  image.reserve(image.caption_rect(frame.caption));
  image.draw_range_rings();
  image.draw_points(frame.points);
  if (frame.draw_fov) image.draw_fov(frame.fov_left_yaw_rad, frame.fov_right_yaw_rad);
  for (const BevBox& b : frame.truth) image.draw_truth_box(b);
  for (const BevBox& b : frame.boxes) image.draw_box(b);
  image.draw_ego();
  image.draw_range_ring_labels();
  for (const BevTrack& t : frame.tracks) image.draw_track(t);
  image.draw_legend();
  image.draw_scale_bar();
  image.draw_caption(frame.caption);
}

}  // namespace otl::report
