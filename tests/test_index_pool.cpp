#include <catch2/catch.hpp>

#include <set>

#include "otl/core/index_pool.hpp"

TEST_CASE("IndexPool hands out every index once, then refuses", "[core][containers]") {
  otl::StaticIndexPool<4> pool;
  std::set<otl::IndexPoolRef::Index> seen;
  for (int i = 0; i < 4; ++i) {
    const auto index = pool.acquire();
    REQUIRE(index != otl::IndexPoolRef::kInvalid);
    CHECK(index < 4);
    seen.insert(index);
  }
  CHECK(seen.size() == 4);
  CHECK(pool.acquire() == otl::IndexPoolRef::kInvalid);
  CHECK(pool.refused() == 1);
  CHECK(pool.used() == 4);
  CHECK(pool.release(2) == otl::Status::ok);
  CHECK(pool.release(2) == otl::Status::invalid_argument);  // double release caught
  CHECK(pool.release(17) == otl::Status::invalid_argument);
  CHECK(pool.acquire() == 2);
  pool.reset();
  CHECK(pool.available() == 4);
  CHECK(pool.acquire() == 0);
}

TEST_CASE("BoundedIndexPool sizes itself from an arena", "[core][containers]") {
  alignas(4) unsigned char buffer[16];
  otl::Arena arena(buffer, sizeof buffer);
  otl::BoundedIndexPool pool;
  CHECK(pool.acquire() == otl::IndexPoolRef::kInvalid);
  REQUIRE(pool.init(arena, 4) == otl::Status::ok);
  CHECK(pool.capacity() == 4);
  otl::BoundedIndexPool more;
  CHECK(more.init(arena, 1) == otl::Status::capacity_exceeded);
}
