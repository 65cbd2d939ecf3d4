// Controls of the allocation-proof harness (tests/support).
//
// Negative controls first: each allocation path a steady-state loop could hide behind
// must be seen, or a broken hook would report a silent "0 allocations" everywhere.
// Then the positive controls: the fixed-size building blocks the pipeline is made of
// allocate nothing.  Every count is read before the Catch2 macro that checks it
// (Catch allocates for its own bookkeeping).

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "otl/core/arena.hpp"
#include "otl/core/byte_io.hpp"
#include "otl/core/crc32.hpp"
#include "otl/core/eigen.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/index_pool.hpp"
#include "otl/core/random.hpp"
#include "otl/core/ring_buffer.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/test/alloc_counter.hpp"

namespace {

using otl::test::keep_alive;

struct HeapUse {
  std::size_t allocations = 0;
  std::size_t deallocations = 0;
};

template <class Body>
HeapUse heap_use_of(Body&& body) {
  otl::test::AllocRegion region;
  body();
  return HeapUse{region.allocations(), region.deallocations()};
}

// Over-aligned, so new picks the align_val_t forms.
struct alignas(64) CacheLine {
  unsigned char bytes[64];
};

constexpr std::size_t kCloudSize = 1000;

void fill_cloud(otl::PointXYZI (&cloud)[kCloudSize]) {
  otl::Pcg32 rng(11U);
  for (otl::PointXYZI& p : cloud) {
    p.x = rng.uniform_float(-40.0F, 40.0F);
    p.y = rng.uniform_float(-40.0F, 40.0F);
    p.z = rng.uniform_float(-2.0F, 3.0F);
    p.intensity = rng.uniform_float();
  }
}

// One frame's worth of fixed-size geometry: transform, centroid, covariance and its
// inverse, box corners, projection.  Returns a checksum so nothing is optimised away.
float fixed_size_frame_math(const otl::PointXYZI (&cloud)[kCloudSize]) noexcept {
  otl::RigidTransform lidar_to_vehicle;
  lidar_to_vehicle.rotation = Eigen::AngleAxisf(0.3F, otl::Vec3f::UnitZ()).toRotationMatrix();
  lidar_to_vehicle.translation = otl::Vec3f(1.2F, 0.0F, 1.7F);
  const otl::RigidTransform round_trip = lidar_to_vehicle.inverse() * lidar_to_vehicle;

  otl::Vec3f centroid = otl::Vec3f::Zero();
  otl::Mat3f second_moment = otl::Mat3f::Zero();
  for (const otl::PointXYZI& p : cloud) {
    const otl::Vec3f v = round_trip.apply(lidar_to_vehicle.apply(otl::Vec3f(p.x, p.y, p.z)));
    centroid += v;
    second_moment += v * v.transpose();
  }
  const float n = static_cast<float>(kCloudSize);
  centroid /= n;
  const otl::Mat3f covariance = second_moment / n - centroid * centroid.transpose();
  const otl::Mat3f information = (covariance + 1e-3F * otl::Mat3f::Identity()).inverse();

  otl::Box3 box;
  box.center = centroid;
  box.size = otl::Vec3f(4.0F, 1.8F, 1.5F);
  box.yaw_rad = 0.5F;
  otl::Vec3f corners[8];
  box.corners(corners);

  otl::Projection camera;
  camera.matrix << 700.0F, 0.0F, 600.0F, 0.0F, 0.0F, 700.0F, 180.0F, 0.0F, 0.0F, 0.0F, 1.0F, 0.0F;
  float checksum = information.sum() + box.volume();
  for (const otl::Vec3f& corner : corners) {
    otl::Vec2f pixel = otl::Vec2f::Zero();
    if (camera.project(otl::Vec3f(corner.y(), corner.z(), corner.x() + 10.0F), pixel)) checksum += pixel.sum();
  }
  return checksum;
}

}  // namespace

// ---- negative controls: the harness sees every allocation path ------------------------

TEST_CASE("every operator new form is counted, every delete too", "[alloc][control]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const HeapUse scalar = heap_use_of([] {
    int* p = new int(1);
    keep_alive(p);
    delete p;  // sized delete
  });
  const HeapUse array = heap_use_of([] {
    int* p = new int[4];
    keep_alive(p);
    delete[] p;
  });
  const HeapUse nothrow = heap_use_of([] {
    int* p = new (std::nothrow) int(2);
    keep_alive(p);
    delete p;
  });
  const HeapUse aligned = heap_use_of([] {
    CacheLine* p = new CacheLine();
    keep_alive(p);
    delete p;
  });
  const HeapUse aligned_array = heap_use_of([] {
    CacheLine* p = new CacheLine[2];
    keep_alive(p);
    delete[] p;
  });
  const HeapUse aligned_nothrow = heap_use_of([] {
    void* p = ::operator new(sizeof(CacheLine), std::align_val_t{alignof(CacheLine)}, std::nothrow);
    keep_alive(p);
    ::operator delete(p, std::align_val_t{alignof(CacheLine)}, std::nothrow);
  });
  for (const HeapUse& use : {scalar, array, nothrow, aligned, aligned_array, aligned_nothrow}) {
    CHECK(use.allocations == 1);
    CHECK(use.deallocations == 1);
  }
}

TEST_CASE("std::vector growth is counted", "[alloc][control]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const HeapUse use = heap_use_of([] {
    std::vector<int> values;
    for (int i = 0; i < 100; ++i) values.push_back(i);
    keep_alive(values.data());
  });
  CHECK(use.allocations >= 2);  // at least one reallocation on the way to 100 elements
  CHECK(use.deallocations == use.allocations);
}

TEST_CASE("malloc and free are counted", "[alloc][control]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const HeapUse use = heap_use_of([] {
    void* p = std::malloc(32);
    keep_alive(p);
    std::free(p);
  });
  CHECK(use.allocations == 1);
  CHECK(use.deallocations == 1);
}

TEST_CASE("calloc, realloc, posix_memalign and aligned_alloc are counted", "[alloc][control]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const HeapUse use = heap_use_of([] {
    void* zeroed = std::calloc(4, 8);
    keep_alive(zeroed);
    void* grown = std::realloc(zeroed, 256);
    keep_alive(grown);
    void* memaligned = nullptr;
    if (posix_memalign(&memaligned, 64, 128) != 0) memaligned = nullptr;
    keep_alive(memaligned);
    void* c11_aligned = std::aligned_alloc(64, 128);
    keep_alive(c11_aligned);
    std::free(grown);
    std::free(memaligned);
    std::free(c11_aligned);
  });
  CHECK(use.allocations == 4);
  CHECK(use.deallocations == 3);  // realloc releases the calloc block itself
}

TEST_CASE("a dynamic Eigen matrix is counted (Eigen allocates through malloc)", "[alloc][control][eigen]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const HeapUse use = heap_use_of([] {
    Eigen::MatrixXf m(16, 16);
    m.setZero();
    keep_alive(m.data());
  });
  CHECK(use.allocations >= 1);
  CHECK(use.deallocations == use.allocations);
}

// ---- positive controls: the fixed-size building blocks are heap-free -------------------

TEST_CASE("fixed-size Eigen math on 1000 points allocates nothing", "[alloc][eigen]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  otl::PointXYZI cloud[kCloudSize];
  fill_cloud(cloud);
  float checksum = 0.0F;
  const HeapUse use = heap_use_of([&] {
    for (int frame = 0; frame < 10; ++frame) checksum += fixed_size_frame_math(cloud);
  });
  CHECK(use.allocations == 0);
  CHECK(use.deallocations == 0);
  CHECK(std::isfinite(checksum));
}

TEST_CASE("otl core containers and utilities allocate nothing", "[alloc][core]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  alignas(16) static unsigned char arena_buffer[4096];
  otl::Arena arena(arena_buffer, sizeof arena_buffer);
  otl::BoundedVector<float> ranges;
  const otl::Status init_status = ranges.init(arena, 256);
  std::uint32_t checksum = 0;

  const HeapUse use = heap_use_of([&] {
    otl::StaticVector<otl::PointXYZI, 64> points;
    for (int i = 0; i < 100; ++i) (void)points.push_back(otl::PointXYZI{1.0F, 2.0F, 3.0F, 0.5F});
    points.swap_remove(3);

    otl::StaticRingBuffer<std::uint32_t, 8> history;
    for (std::uint32_t i = 0; i < 20; ++i) (void)history.push_overwrite(i);

    otl::StaticIndexPool<16> pool;
    const otl::IndexPoolRef::Index slot = pool.acquire();
    (void)pool.release(slot);

    otl::Pcg32 rng(2021U, 7U);
    for (int i = 0; i < 300; ++i) (void)ranges.push_back(rng.uniform_float(0.0F, 80.0F));
    checksum += rng.poisson(3.0) + static_cast<std::uint32_t>(rng.normal() > 0.0);

    std::uint8_t record[64] = {};
    otl::ByteWriter writer(otl::ByteSpan(record, sizeof record));
    (void)writer.write_u32(history.back());
    (void)writer.write_f64(rng.uniform_double());
    otl::ByteReader reader(writer.written());
    std::uint32_t newest = 0;
    (void)reader.read_u32(newest);

    checksum += otl::crc32(writer.written()) + newest + static_cast<std::uint32_t>(points.size());
  });
  CHECK(use.allocations == 0);
  CHECK(use.deallocations == 0);
  CHECK(init_status == otl::Status::ok);
  CHECK(ranges.size() == 256);
  CHECK(ranges.dropped() == 44);
  CHECK(checksum != 0);
}

TEST_CASE("NoAllocScope stays quiet around heap-free code", "[alloc][eigen]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  otl::PointXYZI cloud[kCloudSize];
  fill_cloud(cloud);
  float checksum = 0.0F;
  {
    otl::test::NoAllocScope guard;  // would abort the binary on any allocation
    checksum = fixed_size_frame_math(cloud);
  }
  CHECK(std::isfinite(checksum));
}

// Hidden (not discovered by ctest): run `otl_alloc_tests "[.abortdemo]"` by hand, or under
// gdb / qemu -g, to see the abort and the allocating call site.
TEST_CASE("NoAllocScope aborts with a message on the first allocation", "[.abortdemo]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  otl::test::NoAllocScope guard;
  int* p = new int(7);  // aborts here: "heap allocation inside NoAllocScope via operator new (4 bytes)"
  keep_alive(p);
  delete p;
}
