#pragma once
// Bird's-eye-view raster of one frame: points, cluster boxes coloured by class, pseudo-label
// fills, ground-truth boxes (dashed), track ids and trails, the camera's field of view,
// labelled range rings, a metre scale bar, a legend; written as PNG (stb_image_write,
// atomic replace).  The image is in the LiDAR frame: x forward is up, y left is left, the
// ego vehicle at a chosen pixel.  Host code.
//
// The replay (and `otl view`) only fill BevFrame; render() draws everything in a fixed
// order.  Text never overlaps other text: the legend, caption, scale bar and ring labels
// reserve their rectangles first, then every track id takes the first free one of a few
// positions around its marker (place_label); an id with no free position is left out and
// counted (hidden_labels(), said in the caption).

#include <cstdint>
#include <string>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/core/status.hpp"
#include "otl/report/metrics.hpp"

namespace otl::report {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Rgb& o) const noexcept { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const noexcept { return !(*this == o); }
};

/// The class palette (car blue, pedestrian red, cyclist green, anything else yellow).
Rgb class_colour(std::uint32_t class_id) noexcept;
constexpr Rgb kBevBackground{12, 12, 16};

enum class PointShade {
  intensity,  ///< grey from reflectance in [0, 1]
  height,     ///< grey from z in [height_min_m, height_max_m]
};

struct BevConfig {
  std::uint32_t width_px = 800;
  std::uint32_t height_px = 800;
  float metres_per_px = 0.1F;  ///< 800 px = 80 m
  float ego_col_px = 400.0F;   ///< ego position in the image (pixel units, may be fractional)
  float ego_row_px = 600.0F;   ///< 60 m visible ahead, 20 m behind by default
  PointShade shade = PointShade::intensity;
  float height_min_m = -2.0F;  ///< KITTI: the road is ~1.7 m below the sensor
  float height_max_m = 1.0F;
  float range_ring_step_m = 10.0F;  ///< 0: no rings
  std::uint32_t text_scale = 2;     ///< stb_easy_font pixels per font unit

  /// invalid_config unless 16 <= width, height <= 8192, metres_per_px > 0, all finite,
  /// height_min_m < height_max_m, range_ring_step_m 0 or >= 2 px, 1 <= text_scale <= 8.
  Status validate() const noexcept;
};

/// A cluster's box: outline in the predicted class colour (grey when kUnlabelled), filled
/// (translucent) in the pseudo-label's colour when the Label Generator gave it one.
struct BevBox {
  Box3 box;
  std::uint32_t predicted_class = kUnlabelled;
  std::uint32_t pseudo_label = kUnlabelled;
};

/// A track: trail (LiDAR frame of the drawn frame, metres, oldest first, last = now) and
/// its id written next to the newest position.
struct BevTrack {
  std::uint32_t id = 0;
  std::uint32_t class_id = kUnlabelled;
  std::vector<Vec2f> trail_m;
};

/// A pixel rectangle [col, col + width) x [row, row + height).
struct PixelRect {
  int col = 0;
  int row = 0;
  int width = 0;
  int height = 0;
  bool overlaps(const PixelRect& o) const noexcept {
    return col < o.col + o.width && o.col < col + width && row < o.row + o.height && o.row < row + height;
  }
};

struct BevFrame {
  PointView points;
  std::vector<BevBox> boxes;
  /// Ground-truth boxes (e.g. KITTI labels in the LiDAR frame), drawn dashed in the colour
  /// of predicted_class (their true class; kUnlabelled: another type, yellow "unknown").
  std::vector<BevBox> truth;
  std::vector<BevTrack> tracks;
  bool draw_fov = false;
  float fov_left_yaw_rad = 0.0F;   ///< left edge of the camera's view, from +x counter-clockwise
  float fov_right_yaw_rad = 0.0F;  ///< right edge (negative for a forward camera)
  std::string caption;             ///< e.g. "sequence 0000 frame 42"
};

class BevImage {
 public:
  /// Allocates the RGB raster and clears it; invalid_config from validate().
  Status init(const BevConfig& config);
  const BevConfig& config() const noexcept { return config_; }
  std::uint32_t width() const noexcept { return config_.width_px; }
  std::uint32_t height() const noexcept { return config_.height_px; }
  /// Row-major RGB, 3 bytes a pixel.
  const std::vector<std::uint8_t>& rgb() const noexcept { return rgb_; }

  /// The pixel holding LiDAR point (x, y); false when it falls outside (or is not finite).
  bool to_pixel(float x_m, float y_m, int& col, int& row) const noexcept;
  /// Pixel coordinates as floats (no rounding, no bounds check).
  Vec2f to_pixel_f(float x_m, float y_m) const noexcept;

  Rgb pixel(int col, int row) const noexcept;  ///< background outside the image
  void set_pixel(int col, int row, Rgb c) noexcept;  ///< clipped
  void blend_pixel(int col, int row, Rgb c, float alpha) noexcept;
  void fill(Rgb c) noexcept;
  void fill_rect(int col, int row, int width, int height, Rgb c, float alpha = 1.0F) noexcept;
  /// Straight line between pixel positions, clipped to the image (far-away ends are fine).
  void draw_line_px(Vec2f from, Vec2f to, Rgb c) noexcept;
  void draw_line_m(Vec2f from_m, Vec2f to_m, Rgb c) noexcept;
  /// Text with its top-left corner at (col, row); returns its width in pixels.
  int draw_text(int col, int row, const std::string& text, Rgb c);
  /// Width and height in pixels text would take at the configured scale.
  int text_width(const std::string& text) const;
  int text_height() const noexcept;

  /// A dashed line (dash_px on, gap_px off) between pixel positions, clipped.
  void draw_dashed_line_px(Vec2f from, Vec2f to, Rgb c, float dash_px = 5.0F, float gap_px = 4.0F) noexcept;

  /// Marks rect as holding text: place_label keeps clear of it.  fill() forgets them all.
  void reserve(const PixelRect& rect);
  /// Writes text near anchor (pixels) at the first position of a fixed list (right-above,
  /// right-below, left-above, left-below, above, below, then the same further out with a
  /// leader line) that lies inside the image and overlaps no reserved rectangle; reserves
  /// it.  False (and hidden_labels() + 1) when every position is taken.
  bool place_label(Vec2f anchor, const std::string& text, Rgb c);
  std::size_t hidden_labels() const noexcept { return hidden_labels_; }
  const std::vector<PixelRect>& reserved() const noexcept { return reserved_; }

  void draw_points(PointView points) noexcept;
  void draw_box(const BevBox& box) noexcept;
  /// The box's outline dashed in its predicted_class colour (yellow "unknown" for kUnlabelled).
  void draw_truth_box(const BevBox& box) noexcept;
  /// Trail, marker and id (through place_label).
  void draw_track(const BevTrack& track);
  void draw_fov(float left_yaw_rad, float right_yaw_rad) noexcept;
  void draw_range_rings() noexcept;
  /// "10 m", "20 m" ... where each ring crosses the ray up and to the right of the ego
  /// position (those inside the image); reserves them.
  void draw_range_ring_labels();
  void draw_ego() noexcept;
  /// Where the legend, the scale bar and the caption go (fixed corners).
  PixelRect legend_rect() const;
  PixelRect scale_bar_rect() const;
  PixelRect caption_rect(const std::string& caption) const;
  void draw_legend();
  /// A bar of a round length (1, 2 or 5 times a power of ten metres, about an eighth of the
  /// image width) with end ticks and its length written above, bottom right.
  void draw_scale_bar();
  /// The bar's length in metres.
  float scale_bar_m() const noexcept;
  void draw_caption(const std::string& caption);

  /// PNG bytes of the raster (false when the encoder fails).
  bool encode_png(std::vector<std::uint8_t>& out) const;
  /// encode_png + ports/posix write_file_atomic; false with error "path: reason".
  bool write_png(const std::string& path, std::string& error) const;

 private:
  void fill_convex_polygon(const Vec2f* corners, int count, Rgb c, float alpha) noexcept;
  void box_ring(const Box3& box, Vec2f ring[4]) const noexcept;
  bool free_for_text(const PixelRect& rect) const noexcept;
  BevConfig config_;
  std::vector<std::uint8_t> rgb_;
  std::vector<PixelRect> reserved_;
  std::size_t hidden_labels_ = 0;
};

/// Clears image and draws frame: rings, points, field of view, ground truth (dashed),
/// boxes, trails, ego, then the text: legend, scale bar, ring labels, track ids (never
/// overlapping), caption (with "N ids not shown" when some had no room).
void render(const BevFrame& frame, BevImage& image);

/// PNG bytes of any RGB raster (3 bytes a pixel); the BEV image and tests use it.
bool encode_png_rgb(const std::uint8_t* rgb, std::uint32_t width, std::uint32_t height, std::vector<std::uint8_t>& out);

}  // namespace otl::report
