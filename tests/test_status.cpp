#include <catch2/catch.hpp>

#include <cstring>
#include <set>
#include <string>

#include "otl/core/result.hpp"
#include "otl/core/status.hpp"

TEST_CASE("every status has a distinct, non-empty name", "[core][status]") {
  std::set<std::string> names;
  const int last = static_cast<int>(otl::Status::not_found);
  for (int i = 0; i <= last; ++i) {
    const char* name = otl::to_string(static_cast<otl::Status>(i));
    REQUIRE(name != nullptr);
    CHECK(std::strlen(name) > 0);
    CHECK(std::string(name) != "unknown_status");
    names.insert(name);
  }
  CHECK(names.size() == static_cast<std::size_t>(last + 1));
  CHECK(std::string(otl::to_string(static_cast<otl::Status>(200))) == "unknown_status");
}

TEST_CASE("Result holds a value or a status", "[core][status]") {
  otl::Result<int> good(42);
  CHECK(good.ok());
  CHECK(good.value() == 42);
  otl::Result<int> bad(otl::Status::truncated);
  CHECK_FALSE(bad.ok());
  CHECK(bad.status() == otl::Status::truncated);
  CHECK(bad.value_or(-1) == -1);
}

TEST_CASE("one severity order: data problems above capacity, structural errors above all", "[core][status]") {
  using otl::Status;
  const Status ladder[] = {Status::ok,           Status::empty_input,      Status::capacity_exceeded,
                           Status::invalid_argument, Status::out_of_bounds, Status::non_finite_input,
                           Status::numerical_failure, Status::corrupt_data};
  for (std::size_t i = 1; i < sizeof(ladder) / sizeof(ladder[0]); ++i) {
    INFO(otl::to_string(ladder[i - 1]) << " < " << otl::to_string(ladder[i]));
    CHECK(otl::severity(ladder[i - 1]) < otl::severity(ladder[i]));
    CHECK(otl::more_severe(ladder[i - 1], ladder[i]) == ladder[i]);
    CHECK(otl::more_severe(ladder[i], ladder[i - 1]) == ladder[i]);
  }
  CHECK(otl::more_severe(Status::truncated, Status::bad_magic) == Status::truncated);  // a tie keeps the first
  CHECK(otl::severity(static_cast<Status>(200)) > otl::severity(Status::not_found));
}
