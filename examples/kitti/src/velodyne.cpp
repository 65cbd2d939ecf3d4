#include "otl/kitti/velodyne.hpp"

#include "otl/core/byte_io.hpp"
#include "otl/posix/file.hpp"

namespace otl::kitti {

namespace {
constexpr std::size_t kRecordBytes = sizeof(otl::PointXYZI);
}  // namespace

Expected<PointCloud> parse_velodyne(const std::uint8_t* data, std::size_t size, const std::string& name) {
  if (size % kRecordBytes != 0) {
    return error_at(name, 0,
                    "size " + std::to_string(size) + " bytes is not a multiple of 16 (x, y, z, reflectance float32)");
  }
  PointCloud cloud;
  cloud.points.resize(size / kRecordBytes);
  // ByteReader fixes the byte order (little-endian) independently of the host.
  otl::ByteReader reader(otl::ConstByteSpan(data, size));
  for (otl::PointXYZI& p : cloud.points) {
    reader.read_f32(p.x);
    reader.read_f32(p.y);
    reader.read_f32(p.z);
    reader.read_f32(p.intensity);
    if (!otl::is_finite(p)) ++cloud.non_finite;
  }
  return cloud;
}

Expected<PointCloud> read_velodyne(const std::string& path) {
  std::vector<std::uint8_t> bytes;
  std::string reason;
  if (!otl::posix::read_file(path, bytes, reason)) return Error{reason};
  return parse_velodyne(bytes.data(), bytes.size(), path);
}

std::vector<std::uint8_t> encode_velodyne(const std::vector<otl::PointXYZI>& points) {
  std::vector<std::uint8_t> bytes(points.size() * kRecordBytes);
  otl::ByteWriter writer(otl::ByteSpan(bytes.data(), bytes.size()));
  for (const otl::PointXYZI& p : points) {
    writer.write_f32(p.x);
    writer.write_f32(p.y);
    writer.write_f32(p.z);
    writer.write_f32(p.intensity);
  }
  return bytes;
}

}  // namespace otl::kitti
