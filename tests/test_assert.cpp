#include <catch2/catch.hpp>

#include <string>

#include "otl/core/assert.hpp"
#include "otl/core/eigen.hpp"
#include "otl/core/static_vector.hpp"

namespace {
int g_failures = 0;
std::string g_last_file;
int g_last_line = 0;
void count_failure(const char* file, int line, const char*) {
  ++g_failures;
  g_last_file = file;
  g_last_line = line;
}

struct CountingHandler {
  CountingHandler() { previous = otl::set_assert_handler(&count_failure); g_failures = 0; }
  ~CountingHandler() { otl::set_assert_handler(previous); }
  otl::AssertHandler previous;
};
}  // namespace

TEST_CASE("OTL_ASSERT reaches the installed hook with file and line", "[core][assert]") {
  CountingHandler guard;
  OTL_ASSERT(1 + 1 == 2);
  CHECK(g_failures == 0);
  const int line = __LINE__ + 1;
  OTL_ASSERT(1 + 1 == 3);
  CHECK(g_failures == 1);
  CHECK(g_last_line == line);
  CHECK(g_last_file.find("test_assert.cpp") != std::string::npos);
  OTL_ASSERT_EXPENSIVE(false);  // tests build with OTL_CHECK_LEVEL=2: every check is on
  CHECK(g_failures == 2);
}

TEST_CASE("eigen_assert goes to the same hook", "[core][assert]") {
  CountingHandler guard;
  Eigen::Matrix<float, 3, 1> v = Eigen::Matrix<float, 3, 1>::Zero();
  volatile Eigen::Index bad = 3;
  float x = v.coeff(0);
  (void)x;
  CHECK(g_failures == 0);
  x = v(bad);  // out of range: Eigen checks it with eigen_assert
  CHECK(g_failures >= 1);
}

TEST_CASE("container misuse is caught by the hook and stays defined", "[core][assert]") {
  CountingHandler guard;
  otl::StaticVector<int, 2> v;
  v.pop_back();  // empty: checked, then ignored
  CHECK(g_failures == 1);
  CHECK(v.size() == 0);
}
