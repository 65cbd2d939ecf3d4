#include <catch2/catch.hpp>

#include <array>
#include <numeric>
#include <vector>

#include "otl/core/static_vector.hpp"

namespace {
// An algorithm written once against the capacity-erased base.
int sum(const otl::VectorRef<int>& values) { return std::accumulate(values.begin(), values.end(), 0); }

struct Tracked {
  static int alive;
  int v = 0;
  explicit Tracked(int x = 0) : v(x) { ++alive; }
  Tracked(const Tracked& o) : v(o.v) { ++alive; }
  Tracked& operator=(const Tracked&) = default;
  ~Tracked() { --alive; }
};
int Tracked::alive = 0;
}  // namespace

TEST_CASE("StaticVector fills to capacity, then refuses and counts", "[core][containers]") {
  otl::StaticVector<int, 4> v;
  CHECK(v.capacity() == 4);
  for (int i = 0; i < 4; ++i) CHECK(v.push_back(i) == otl::Status::ok);
  CHECK(v.full());
  CHECK(v.push_back(99) == otl::Status::capacity_exceeded);
  CHECK(v.emplace_back(100) == otl::Status::capacity_exceeded);
  CHECK(v.size() == 4);
  CHECK(v.dropped() == 2);
  CHECK(v[3] == 3);
  CHECK(sum(v) == 6);
  v.swap_remove(0);
  CHECK(v.size() == 3);
  CHECK(v[0] == 3);
  CHECK(v.resize(10) == otl::Status::capacity_exceeded);
  CHECK(v.size() == 4);
  v.clear();
  CHECK(v.empty());
}

TEST_CASE("StaticVector copies re-point at their own storage", "[core][containers]") {
  otl::StaticVector<int, 3> a;
  a.push_back(1);
  a.push_back(2);
  otl::StaticVector<int, 3> b(a);
  b[0] = 7;
  CHECK(a[0] == 1);
  CHECK(b.data() != a.data());
  otl::StaticVector<int, 3> c;
  c = b;
  CHECK(c.size() == 2);
  CHECK(c[0] == 7);
}

TEST_CASE("StaticVector runs constructors and destructors", "[core][containers]") {
  Tracked::alive = 0;
  {
    otl::StaticVector<Tracked, 3> v;
    CHECK(Tracked::alive == 0);
    v.emplace_back(1);
    v.emplace_back(2);
    CHECK(Tracked::alive == 2);
    v.pop_back();
    CHECK(Tracked::alive == 1);
  }
  CHECK(Tracked::alive == 0);
}

TEST_CASE("BoundedVector takes its capacity from an arena at init", "[core][containers]") {
  alignas(16) unsigned char buffer[64];
  otl::Arena arena(buffer, sizeof buffer);
  otl::BoundedVector<int> v;
  CHECK(v.capacity() == 0);
  CHECK(v.push_back(1) == otl::Status::capacity_exceeded);
  REQUIRE(v.init(arena, 8) == otl::Status::ok);
  CHECK(v.capacity() == 8);
  for (int i = 0; i < 9; ++i) v.push_back(i);
  CHECK(v.size() == 8);
  CHECK(v.dropped() == 2);  // one before init, one past capacity
  CHECK(sum(v) == 28);
  otl::BoundedVector<int> too_big;
  CHECK(too_big.init(arena, 100) == otl::Status::capacity_exceeded);
  CHECK(too_big.capacity() == 0);
  int storage[2];
  otl::BoundedVector<int> caller_owned;
  REQUIRE(caller_owned.init(storage, 2) == otl::Status::ok);
  CHECK(caller_owned.push_back(5) == otl::Status::ok);
  CHECK(caller_owned.data() == storage);
  CHECK(caller_owned.init(nullptr, 3) == otl::Status::invalid_argument);
}

TEST_CASE("VectorRef::assign keeps what fits", "[core][containers]") {
  const std::array<int, 5> src{1, 2, 3, 4, 5};
  otl::StaticVector<int, 3> v;
  CHECK(v.assign(otl::Span<const int>(src.data(), src.size())) == otl::Status::capacity_exceeded);
  CHECK(v.size() == 3);
  CHECK(v[2] == 3);
}
