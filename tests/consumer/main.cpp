// Uses the installed headers and libraries: exits 0 when the core self-test passes.
#include <cstdio>

#include "otl/core/geometry.hpp"
#include "otl/core/self_test.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/version.hpp"  // generated from project(otl VERSION ...) and installed

int main() {
  otl::StaticVector<otl::PointXYZI, 4> points;
  points.push_back(otl::PointXYZI{1.0F, 2.0F, 0.5F, 0.3F});
  const std::uint32_t failures = otl::core_self_test();
  std::printf("otl consumer: otl %s, %zu point(s), core self-test failures 0x%x\n", otl::kVersion, points.size(),
              static_cast<unsigned>(failures));
  return failures == 0 && points.size() == 1 ? 0 : 1;
}
