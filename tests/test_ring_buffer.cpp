#include <catch2/catch.hpp>

#include "otl/core/ring_buffer.hpp"

TEST_CASE("StaticRingBuffer is FIFO and refuses when full", "[core][containers]") {
  otl::StaticRingBuffer<int, 3> r;
  CHECK(r.push(1) == otl::Status::ok);
  CHECK(r.push(2) == otl::Status::ok);
  CHECK(r.push(3) == otl::Status::ok);
  CHECK(r.push(4) == otl::Status::capacity_exceeded);
  CHECK(r.dropped() == 1);
  int out = 0;
  CHECK(r.pop(out) == otl::Status::ok);
  CHECK(out == 1);
  CHECK(r.push(5) == otl::Status::ok);  // wraps around
  CHECK(r[0] == 2);
  CHECK(r[2] == 5);
  CHECK(r.front() == 2);
  CHECK(r.back() == 5);
  while (r.pop(out) == otl::Status::ok) {
  }
  CHECK(r.empty());
  CHECK(r.pop(out) == otl::Status::empty_input);
}

TEST_CASE("push_overwrite keeps the newest elements and counts the loss", "[core][containers]") {
  otl::StaticRingBuffer<int, 3> r;
  for (int i = 0; i < 3; ++i) CHECK(r.push_overwrite(i) == otl::Status::ok);
  for (int i = 3; i < 7; ++i) CHECK(r.push_overwrite(i) == otl::Status::capacity_exceeded);
  CHECK(r.overwritten() == 4);
  CHECK(r.size() == 3);
  CHECK(r[0] == 4);
  CHECK(r[1] == 5);
  CHECK(r[2] == 6);
}

TEST_CASE("BoundedRingBuffer takes its slots from an arena", "[core][containers]") {
  alignas(8) unsigned char buffer[32];
  otl::Arena arena(buffer, sizeof buffer);
  otl::BoundedRingBuffer<double> r;
  CHECK(r.push(1.0) == otl::Status::capacity_exceeded);
  CHECK(r.push_overwrite(1.0) == otl::Status::capacity_exceeded);
  REQUIRE(r.init(arena, 4) == otl::Status::ok);
  for (int i = 0; i < 5; ++i) r.push(i);
  CHECK(r.size() == 4);
  CHECK(r.dropped() == 3);
  otl::BoundedRingBuffer<double> r2;
  CHECK(r2.init(arena, 1) == otl::Status::capacity_exceeded);
}
