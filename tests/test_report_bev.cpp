#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>

#include "otl/report/bev.hpp"
#include "test_report_support.hpp"

using namespace otl::report;
using otl::Box3;
using otl::PointView;
using otl::PointXYZI;
using otl::Status;
using otl::Vec2f;
using otl::Vec3f;

namespace {

/// 0.125 m per pixel is exact in binary, so metre -> pixel maps are exact in the tests.
BevConfig exact_config() {
  BevConfig c;
  c.metres_per_px = 0.125F;
  c.range_ring_step_m = 0.0F;
  return c;
}

BevImage blank(const BevConfig& c = exact_config()) {
  BevImage image;
  REQUIRE(image.init(c) == Status::ok);
  return image;
}

std::size_t pixels_with(const BevImage& image, Rgb colour) {
  std::size_t n = 0;
  for (int r = 0; r < static_cast<int>(image.height()); ++r) {
    for (int c = 0; c < static_cast<int>(image.width()); ++c) n += image.pixel(c, r) == colour ? 1U : 0U;
  }
  return n;
}

/// colour within one pixel of (col, row): line rasterisation may round either way.
bool near_colour(const BevImage& image, int col, int row, Rgb colour) {
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      if (image.pixel(col + dc, row + dr) == colour) return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("bev config validation", "[report][bev]") {
  CHECK(BevConfig{}.validate() == Status::ok);
  BevConfig c;
  c.metres_per_px = 0.0F;
  CHECK(c.validate() == Status::invalid_config);
  c = BevConfig{};
  c.width_px = 8;
  CHECK(c.validate() == Status::invalid_config);
  c = BevConfig{};
  c.ego_col_px = NAN;
  CHECK(c.validate() == Status::invalid_config);
  c = BevConfig{};
  c.range_ring_step_m = 0.1F;  // one ring a pixel: refused
  CHECK(c.validate() == Status::invalid_config);
  c = BevConfig{};
  c.height_min_m = 2.0F;
  BevImage image;
  CHECK(image.init(c) == Status::invalid_config);
  std::string error;
  CHECK_FALSE(image.write_png("/tmp/never.png", error));
}

TEST_CASE("a point at a known position colours the expected pixel", "[report][bev]") {
  BevImage image = blank();
  const std::vector<PointXYZI> points = {{10.0F, 0.0F, -1.0F, 1.0F},  // 10 m ahead: 80 px above the ego
                                         {0.0F, 5.0F, -1.0F, 0.0F},   // 5 m left: 40 px left
                                         {500.0F, 0.0F, 0.0F, 1.0F},  // outside: dropped
                                         {NAN, 1.0F, 0.0F, 1.0F}};
  int col = 0;
  int row = 0;
  REQUIRE(image.to_pixel(10.0F, 0.0F, col, row));
  CHECK(col == 400);
  CHECK(row == 520);
  CHECK_FALSE(image.to_pixel(500.0F, 0.0F, col, row));
  image.draw_points(PointView(points.data(), points.size()));
  CHECK(image.pixel(400, 520) == Rgb{255, 255, 255});
  CHECK(image.pixel(360, 600) == Rgb{60, 60, 60});  // intensity 0: darkest grey, still visible
  CHECK(image.pixel(401, 520) == kBevBackground);
  CHECK(pixels_with(image, kBevBackground) == 800U * 800U - 2U);
}

TEST_CASE("height shading maps the configured z range to grey", "[report][bev]") {
  BevConfig c = exact_config();
  c.shade = PointShade::height;
  BevImage image = blank(c);
  const std::vector<PointXYZI> points = {{8.0F, 0.0F, 1.0F, 0.0F}, {16.0F, 0.0F, -2.0F, 1.0F}, {24.0F, 0.0F, 9.0F, 0.0F}};
  image.draw_points(PointView(points.data(), points.size()));
  CHECK(image.pixel(400, 536).r == 255);  // z = height_max_m
  CHECK(image.pixel(400, 472).r == 60);   // z = height_min_m
  CHECK(image.pixel(400, 408).r == 255);  // above the range: clamped
}

TEST_CASE("a box's outline is drawn in its predicted class colour", "[report][bev]") {
  BevImage image = blank();
  BevBox b;
  b.box = Box3{Vec3f(20.0F, 5.0F, -1.0F), Vec3f(4.0F, 2.0F, 1.5F), 0.0F};  // x 18..22, y 4..6
  b.predicted_class = kCar;
  image.draw_box(b);
  const Rgb car = class_colour(kCar);
  // Columns: 400 - y / 0.125 -> y 6 = col 352, y 4 = col 368; rows: x 22 = row 424, x 18 = row 456.
  CHECK(image.pixel(360, 424) == car);  // front edge
  CHECK(image.pixel(360, 456) == car);  // rear edge
  CHECK(image.pixel(352, 440) == car);  // left edge
  CHECK(image.pixel(368, 440) == car);  // right edge
  CHECK(image.pixel(360, 430) == car);  // heading tick from the centre to the front
  CHECK(image.pixel(356, 450) == kBevBackground);  // inside, no pseudo-label: not filled
  CHECK(image.pixel(350, 440) == kBevBackground);  // outside
}

TEST_CASE("a pseudo-labelled box is filled in the pseudo-label colour", "[report][bev]") {
  BevImage image = blank();
  BevBox b;
  b.box = Box3{Vec3f(20.0F, 5.0F, -1.0F), Vec3f(4.0F, 2.0F, 1.5F), 0.0F};
  b.predicted_class = kCar;
  b.pseudo_label = kPedestrian;
  image.draw_box(b);
  const Rgb inside = image.pixel(356, 450);
  const Rgb red = class_colour(kPedestrian);
  CHECK(inside != kBevBackground);
  CHECK(inside.r > inside.b);
  CHECK(inside.r == static_cast<std::uint8_t>(std::lround(kBevBackground.r + 0.45F * (red.r - kBevBackground.r))));
  CHECK(image.pixel(350, 440) == kBevBackground);
}

TEST_CASE("a rotated box: its corners land where the yaw puts them", "[report][bev]") {
  BevImage image = blank();
  BevBox b;
  b.box = Box3{Vec3f(20.0F, 0.0F, -1.0F), Vec3f(4.0F, 2.0F, 1.5F), 1.5707963F};  // length along +y
  b.predicted_class = kCyclist;
  image.draw_box(b);
  const Rgb green = class_colour(kCyclist);
  // Spans y -2..2 (cols 384..416) and x 19..21 (rows 432..448).
  CHECK(near_colour(image, 384, 440, green));
  CHECK(near_colour(image, 416, 440, green));
  CHECK(near_colour(image, 400, 432, green));
  CHECK(near_colour(image, 400, 448, green));
  CHECK_FALSE(near_colour(image, 400, 425, green));  // the unrotated box would reach row 424
}

TEST_CASE("text renders pixels inside its box only", "[report][bev]") {
  BevImage image = blank();
  CHECK(image.draw_text(100, 100, "", Rgb{255, 255, 255}) == 0);
  CHECK(pixels_with(image, Rgb{255, 255, 255}) == 0);
  const int width = image.draw_text(100, 100, "id 42", Rgb{255, 255, 255});
  CHECK(width == image.text_width("id 42"));
  CHECK(width > 20);
  std::size_t inside = 0;
  std::size_t total = 0;
  for (int r = 0; r < 800; ++r) {
    for (int c = 0; c < 800; ++c) {
      if (image.pixel(c, r) != Rgb{255, 255, 255}) continue;
      ++total;
      inside += c >= 100 && c < 100 + width && r >= 100 && r < 100 + 2 * image.text_height() ? 1U : 0U;
    }
  }
  CHECK(total > 50);
  CHECK(inside == total);
  // Different text, different pixels.
  BevImage other = blank();
  other.draw_text(100, 100, "id 43", Rgb{255, 255, 255});
  CHECK(other.rgb() != image.rgb());
}

TEST_CASE("track trail id field of view and hostile geometry", "[report][bev]") {
  BevImage image = blank();
  BevTrack t;
  t.id = 7;
  t.class_id = kCar;
  t.trail_m = {Vec2f(5.0F, 0.0F), Vec2f(8.0F, 0.0F), Vec2f(12.0F, 0.0F)};
  image.draw_track(t);
  const Rgb car = class_colour(kCar);
  CHECK(image.pixel(400, 520) == car);    // newest segment (8 -> 12 m) at full colour
  const Rgb old = image.pixel(400, 550);  // oldest segment (5 -> 8 m) faded towards the background
  CHECK(old != kBevBackground);
  CHECK(old != car);
  CHECK(old.b > old.r);
  const std::size_t coloured = pixels_with(image, car);
  CHECK(coloured > 33 + 25 + 20);  // segment + 5x5 marker + the id's text
  image.draw_fov(0.5F, -0.5F);
  // 20 m along yaw +-0.5: x = 17.55 m (row 459.6), y = +-9.59 m (col 323.3 / 476.7).
  const auto non_background_near = [&](int col, int row) {
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (image.pixel(col + dc, row + dr) != kBevBackground) return true;
      }
    }
    return false;
  };
  CHECK(non_background_near(323, 459));
  CHECK(non_background_near(476, 459));
  CHECK(image.pixel(400, 300) == kBevBackground);  // straight ahead lies between the two lines
  CHECK(image.pixel(300, 459) == kBevBackground);  // outside the left line
  // Far away, huge or NaN input is clipped or skipped, never a crash.
  BevBox huge;
  huge.box = Box3{Vec3f(1e30F, -1e30F, 0.0F), Vec3f(1e30F, 1e30F, 1.0F), 0.3F};
  huge.pseudo_label = kCar;
  image.draw_box(huge);
  BevBox nan_box;
  nan_box.box.center = Vec3f(NAN, 0.0F, 0.0F);
  image.draw_box(nan_box);
  BevTrack wild;
  wild.trail_m = {Vec2f(NAN, 0.0F), Vec2f(1e20F, 1e20F), Vec2f(3.0F, 3.0F)};
  image.draw_track(wild);
  image.draw_fov(NAN, INFINITY);
  image.draw_line_px(Vec2f(-1e9F, -1e9F), Vec2f(1e9F, 1e9F), Rgb{1, 2, 3});  // the diagonal
  CHECK(image.pixel(400, 400) == Rgb{1, 2, 3});
}

TEST_CASE("render draws a whole frame and the PNG reads back", "[report][bev]") {
  BevConfig c;
  BevImage image;
  REQUIRE(image.init(c) == Status::ok);
  std::vector<PointXYZI> points;
  for (int i = 0; i < 2000; ++i) points.push_back({static_cast<float>(i % 50), static_cast<float>(i / 50 - 20), -1.5F, 0.5F});
  BevFrame frame;
  frame.points = PointView(points.data(), points.size());
  for (std::uint32_t k = 0; k < 3; ++k) {
    BevBox b;
    b.box = Box3{Vec3f(10.0F + 8.0F * static_cast<float>(k), -6.0F, -1.0F), Vec3f(3.0F, 2.0F, 1.5F), 0.2F};
    b.predicted_class = k;
    b.pseudo_label = k == 1 ? kPedestrian : kUnlabelled;
    frame.boxes.push_back(b);
  }
  BevTrack t;
  t.id = 3;
  t.class_id = kPedestrian;
  t.trail_m = {Vec2f(15.0F, 10.0F), Vec2f(16.0F, 9.0F)};
  frame.tracks.push_back(t);
  frame.draw_fov = true;
  frame.fov_left_yaw_rad = 0.7F;
  frame.fov_right_yaw_rad = -0.7F;
  frame.caption = "sequence 0000 frame 12";
  render(frame, image);
  for (std::uint32_t k = 0; k < 4; ++k) CHECK(pixels_with(image, class_colour(k)) > 0);

  const std::string dir = test::temp_dir();
  const std::string path = dir + "/bev_000012.png";
  std::string error;
  REQUIRE(image.write_png(path, error));
  int w = 0;
  int h = 0;
  int channels = 0;
  unsigned char* pixels = stbi_load(path.c_str(), &w, &h, &channels, 3);
  REQUIRE(pixels != nullptr);
  CHECK(w == 800);
  CHECK(h == 800);
  CHECK(channels == 3);
  CHECK(std::vector<std::uint8_t>(pixels, pixels + 800 * 800 * 3) == image.rgb());
  stbi_image_free(pixels);
  CHECK(std::remove(path.c_str()) == 0);
  CHECK(rmdir(dir.c_str()) == 0);  // nothing else (no temporary) left behind

  CHECK_FALSE(image.write_png("/nonexistent_otl_dir/bev.png", error));
  CHECK(error.find("/nonexistent_otl_dir/bev.png") != std::string::npos);
}

TEST_CASE("encode_png_rgb refuses empty and oversized rasters", "[report][bev]") {
  std::vector<std::uint8_t> out;
  const std::uint8_t rgb[3] = {1, 2, 3};
  CHECK(encode_png_rgb(rgb, 1, 1, out));
  CHECK(out.size() > 8);
  CHECK(out[1] == 'P');
  CHECK_FALSE(encode_png_rgb(nullptr, 1, 1, out));
  CHECK_FALSE(encode_png_rgb(rgb, 0, 1, out));
  CHECK_FALSE(encode_png_rgb(rgb, 70000, 1, out));
}

TEST_CASE("a ground-truth box is dashed in its class colour, other types in yellow", "[report][bev]") {
  BevImage image = blank();
  BevBox b;
  b.box = Box3{Vec3f(20.0F, 5.0F, -1.0F), Vec3f(4.0F, 2.0F, 1.5F), 0.0F};  // rows 424..456 at cols 352, 368
  b.predicted_class = kPedestrian;
  image.draw_truth_box(b);
  const Rgb red = class_colour(kPedestrian);
  std::size_t on = 0;
  std::size_t off = 0;
  for (int row = 426; row <= 454; ++row) (image.pixel(352, row) == red ? on : off) += 1;
  CHECK(on > 8);   // dashes ...
  CHECK(off > 8);  // ... and gaps along the left edge
  CHECK(image.pixel(360, 440) == kBevBackground);  // never filled
  BevImage other = blank();
  b.predicted_class = kUnlabelled;  // a Truck, Tram or Misc label
  other.draw_truth_box(b);
  CHECK(pixels_with(other, class_colour(kUnlabelled)) > 20);
}

TEST_CASE("track ids never overlap: crowded ids move aside or are counted as not shown", "[report][bev]") {
  BevConfig c;
  BevImage image;
  REQUIRE(image.init(c) == Status::ok);
  BevFrame frame;
  // 60 tracks within a metre of each other, 20 m ahead: far more ids than fit around them.
  for (std::uint32_t k = 0; k < 60; ++k) {
    BevTrack t;
    t.id = 100 + k;
    t.class_id = k % 3;
    t.trail_m = {Vec2f(20.0F + 0.1F * static_cast<float>(k % 8), 0.1F * static_cast<float>(k / 8))};
    frame.tracks.push_back(t);
  }
  frame.caption = "crowd";
  render(frame, image);
  const std::vector<PixelRect>& taken = image.reserved();
  for (std::size_t i = 0; i < taken.size(); ++i) {
    for (std::size_t j = i + 1; j < taken.size(); ++j) {
      INFO(i << " and " << j);
      CHECK_FALSE(taken[i].overlaps(taken[j]));
    }
  }
  const std::size_t rings = 6;  // 10 .. 60 m labels: the ray up-right leaves the image after 60 m
  const std::size_t fixed = 3;  // legend, scale bar, caption
  const std::size_t placed = taken.size() - fixed;
  CHECK(placed <= rings + 60);
  CHECK(image.hidden_labels() > 0);
  CHECK(image.hidden_labels() + placed >= 60);  // every id is either placed or counted
  // A lone track keeps its id next to its square (right, above), as before.
  BevImage lone;
  REQUIRE(lone.init(c) == Status::ok);
  BevFrame one;
  one.tracks.push_back(frame.tracks.front());
  render(one, lone);
  CHECK(lone.hidden_labels() == 0);
}

TEST_CASE("the scale bar has a round length and its pixels match it, rings are labelled", "[report][bev]") {
  BevConfig c;  // 800 px at 0.1 m/px: 80 m wide, a 10 m bar of 100 px
  BevImage image;
  REQUIRE(image.init(c) == Status::ok);
  CHECK(image.scale_bar_m() == 10.0F);
  render(BevFrame{}, image);
  const PixelRect box = image.scale_bar_rect();
  const int row = box.row + box.height - 8;  // the bar's line
  int lit = 0;
  for (int col = box.col; col < box.col + box.width; ++col) lit += image.pixel(col, row).r > 200 ? 1 : 0;
  CHECK(lit == 100);
  c.metres_per_px = 0.05F;  // 40 m wide: a 5 m bar
  REQUIRE(image.init(c) == Status::ok);
  CHECK(image.scale_bar_m() == 5.0F);
  // Ring labels were reserved next to the rings (10 m: 100 px up-right of the ego pixel).
  BevImage rings;
  REQUIRE(rings.init(BevConfig{}) == Status::ok);
  rings.draw_range_ring_labels();
  REQUIRE(!rings.reserved().empty());
  const PixelRect first = rings.reserved().front();
  CHECK(std::abs(first.col - (400 + 50 + 3)) <= 2);  // 10 m * sin 30 deg = 50 px right
  CHECK(std::abs(first.row + first.height / 2 - (600 - 87)) <= 3);  // 10 m * cos 30 deg = 87 px up
}
