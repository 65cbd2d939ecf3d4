// otl write-sample DIR: a tiny synthetic KITTI tracking directory (sequence 0000, 3 frames)
// for demos and tests without the real data.  Deterministic: otl::Pcg32 with a fixed seed.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "otl/core/random.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/oxts.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/posix/file.hpp"

namespace otl::cli {
namespace {

constexpr std::uint64_t kSeed = 20110926;
constexpr int kFrames = 3;
constexpr int kGroundPoints = 3000;
constexpr int kObjectPoints = 600;
constexpr float kGroundZ = -1.73F;  // velodyne height above the road on the KITTI car
constexpr float kImageWidth = 1242.0F;
constexpr float kImageHeight = 375.0F;

/// KITTI-like calibration: nominal camera axes (x right, y down, z forward) with the
/// velodyne 27 cm behind and 8 cm above camera 0, and the KITTI P matrices' intrinsics.
kitti::Calibration sample_calibration() {
  kitti::Calibration c;
  c.velo_to_cam << 0, -1, 0, 0, 0, 0, -1, -0.08, 1, 0, 0, -0.27, 0, 0, 0, 1;
  const double baselines_px[4] = {0.0, -387.57, 44.86, -337.28};
  for (std::size_t camera = 0; camera < c.projection.size(); ++camera) {
    c.projection[camera] << 721.5377, 0, 609.5593, baselines_px[camera], 0, 721.5377, 172.854, 0, 0, 0, 1, 0;
    c.has_projection[camera] = true;
  }
  c.imu_to_velo.topRightCorner<3, 1>() = Eigen::Vector3d(-0.81, 0.32, -0.80);
  c.has_imu_to_velo = true;
  return c;
}

otl::Box3 car_box(int frame) {
  otl::Box3 box;
  box.center = otl::Vec3f(8.0F + 0.5F * static_cast<float>(frame), 2.0F, kGroundZ + 0.75F);
  box.size = otl::Vec3f(4.0F, 1.8F, 1.5F);
  box.yaw_rad = 0.1F;
  return box;
}

void add_ground(otl::Pcg32& rng, std::vector<otl::PointXYZI>& points) {
  for (int i = 0; i < kGroundPoints; ++i) {
    const float range = rng.uniform_float(3.0F, 40.0F);
    const float azimuth = rng.uniform_float(-3.14159265F, 3.14159265F);
    const float z = kGroundZ + 0.02F * static_cast<float>(rng.normal());
    points.push_back(otl::PointXYZI{range * std::cos(azimuth), range * std::sin(azimuth), z, rng.uniform_float(0.0F, 0.3F)});
  }
}

/// Points on the four sides and the top of box.
void add_box_surface(otl::Pcg32& rng, const otl::Box3& box, std::vector<otl::PointXYZI>& points) {
  const float c = std::cos(box.yaw_rad);
  const float s = std::sin(box.yaw_rad);
  for (int i = 0; i < kObjectPoints; ++i) {
    otl::Vec3f local(rng.uniform_float(-0.5F, 0.5F), rng.uniform_float(-0.5F, 0.5F), rng.uniform_float(-0.5F, 0.5F));
    const std::uint32_t face = rng.uniform_u32(5);
    if (face < 4) {
      local[static_cast<Eigen::Index>(face / 2)] = (face % 2 == 0) ? -0.5F : 0.5F;
    } else {
      local.z() = 0.5F;
    }
    local = local.cwiseProduct(box.size);
    const otl::Vec3f p(box.center.x() + c * local.x() - s * local.y(), box.center.y() + s * local.x() + c * local.y(),
                       box.center.z() + local.z());
    points.push_back(otl::PointXYZI{p.x(), p.y(), p.z(), rng.uniform_float(0.2F, 0.9F)});
  }
}

/// The image box of box: its projected corners, clipped to the image.
otl::Box2 image_box(const otl::Box3& box, const kitti::Calibration& calibration) {
  otl::Vec3f corners[8];
  box.corners(corners);
  const otl::Projection projection = calibration.velo_to_image();
  otl::Box2 out{kImageWidth, kImageHeight, 0.0F, 0.0F};
  for (const otl::Vec3f& corner : corners) {
    otl::Vec2f pixel;
    if (!projection.project(corner, pixel)) continue;
    out.x1 = std::min(out.x1, std::max(pixel.x(), 0.0F));
    out.y1 = std::min(out.y1, std::max(pixel.y(), 0.0F));
    out.x2 = std::max(out.x2, std::min(pixel.x(), kImageWidth - 1.0F));
    out.y2 = std::max(out.y2, std::min(pixel.y(), kImageHeight - 1.0F));
  }
  return out;
}

kitti::Label car_label(int frame, const kitti::Calibration& calibration) {
  kitti::Label label;
  label.frame = frame;
  label.track_id = 0;
  label.type = kitti::ObjectType::car;
  const otl::Box3 box = car_box(frame);
  kitti::set_label_box_from_velodyne(box, calibration, label);
  label.box2 = image_box(box, calibration);
  label.alpha = static_cast<float>(label.rotation_y - std::atan2(label.location.x(), label.location.z()));
  return label;
}

kitti::Label dont_care_label(int frame) {
  kitti::Label label;
  label.frame = frame;
  label.truncated = -1.0F;
  label.occluded = -1;
  label.alpha = -10.0F;
  label.box2 = otl::Box2{100.0F, 150.0F, 160.0F, 200.0F};
  label.dimensions = Eigen::Vector3d(-1.0, -1.0, -1.0);
  label.location = Eigen::Vector3d(-1000.0, -1000.0, -1000.0);
  label.rotation_y = -10.0;
  return label;
}

kitti::OxtsRecord oxts_record(int frame) {
  kitti::OxtsRecord record;
  record.values[0] = 49.011212804408 + 1e-6 * frame;  // lat, deg (Karlsruhe)
  record.values[1] = 8.4228850417969;                 // lon, deg
  record.values[2] = 112.83;                          // alt, m
  record.values[8] = 5.0;                             // forward speed, m/s
  record.values[24] = 4;                              // navstat
  record.values[25] = 10;                             // numsats
  record.values[26] = record.values[27] = record.values[28] = 4;
  return record;
}

bool write_text(const std::string& path, const std::string& text, std::string& error) {
  return otl::posix::write_file_atomic(path, text.data(), text.size(), error);
}

bool write_sample(const std::string& dir, std::string& error) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  for (const char* sub : {"velodyne/0000", "calib", "label_02", "oxts"}) {
    std::error_code ec;
    fs::create_directories(root / sub, ec);
    if (ec) {
      error = (root / sub).string() + ": " + ec.message();
      return false;
    }
  }
  const kitti::Calibration calibration = sample_calibration();
  otl::Pcg32 rng(kSeed);
  std::string labels;
  std::string oxts;
  for (int frame = 0; frame < kFrames; ++frame) {
    std::vector<otl::PointXYZI> points;
    add_ground(rng, points);
    add_box_surface(rng, car_box(frame), points);
    const std::vector<std::uint8_t> bin = kitti::encode_velodyne(points);
    char name[32];
    std::snprintf(name, sizeof(name), "velodyne/0000/%06d.bin", frame);
    if (!otl::posix::write_file_atomic((root / name).string(), bin.data(), bin.size(), error)) return false;
    labels += kitti::format_tracking_label(car_label(frame, calibration));
    labels += kitti::format_tracking_label(dont_care_label(frame));
    oxts += kitti::format_oxts(oxts_record(frame));
  }
  return write_text((root / "calib/0000.txt").string(), kitti::format_tracking_calibration(calibration), error) &&
         write_text((root / "label_02/0000.txt").string(), labels, error) &&
         write_text((root / "oxts/0000.txt").string(), oxts, error);
}

}  // namespace

int run_write_sample(const Args& args) {
  ParsedArgs p;
  const int usage = parse_or_report(spec_of("write-sample"), args, p);
  if (usage >= 0) return usage;
  const Args& positional = p.inputs;
  std::string error;
  if (!write_sample(positional.front(), error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitFailure;
  }
  std::printf("wrote a synthetic KITTI tracking directory (sequence 0000, %d frames) to %s\n", kFrames,
              positional.front().c_str());
  return kExitOk;
}

}  // namespace otl::cli
