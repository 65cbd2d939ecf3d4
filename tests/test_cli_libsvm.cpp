// The LIBSVM reader of `otl orf-train` / `orf-predict` / `orf-curve` (examples/otl/libsvm.cpp,
// fuzzed by tests/fuzz/fuzz_libsvm.cpp): what it accepts, every refusal as name:line: what.
#include <catch2/catch.hpp>

#include <string>

#include "libsvm.hpp"

using otl::cli::Dataset;
using otl::cli::parse_libsvm;

namespace {

std::string refusal(const std::string& text, std::uint32_t features = 3, std::uint32_t classes = 2) {
  Dataset d;
  std::string error;
  if (parse_libsvm(text, "s.libsvm", features, classes, d, error)) return "accepted";
  return error;
}

}  // namespace

TEST_CASE("libsvm: samples, comments, blank lines, missing features = 0", "[cli][libsvm]") {
  Dataset d;
  std::string error;
  REQUIRE(parse_libsvm("# header\n1 1:0.5 3:-2 # frame 4 cluster 2\n\n0 2:1e3\r\n", "s.libsvm", 3, 2, d, error));
  REQUIRE(d.size() == 2);
  CHECK(d.labels == std::vector<std::uint32_t>{1, 0});
  CHECK(d.rows == std::vector<float>{0.5F, 0.0F, -2.0F, 0.0F, 1000.0F, 0.0F});
  Dataset again;
  REQUIRE(parse_libsvm(otl::cli::to_libsvm(d), "again", 3, 2, again, error));
  CHECK(again.rows == d.rows);
  CHECK(again.labels == d.labels);
}

TEST_CASE("libsvm: every bad line is refused with name:line", "[cli][libsvm]") {
  CHECK(refusal("") == "s.libsvm: no samples");
  CHECK(refusal("# only a comment\n") == "s.libsvm: no samples");
  CHECK(refusal("1 1:1\n2 1:1\n") == "s.libsvm:2: label must be an integer in 0..1");
  CHECK(refusal("-1 1:1\n") == "s.libsvm:1: label must be an integer in 0..1");
  CHECK(refusal("1x 1:1\n") == "s.libsvm:1: label must be an integer in 0..1");
  CHECK(refusal("99999999999999999999999 1:1\n") == "s.libsvm:1: label must be an integer in 0..1");
  CHECK(refusal("1 4:1\n").rfind("s.libsvm:1: bad feature '4:1'", 0) == 0);
  CHECK(refusal("1 0:1\n").rfind("s.libsvm:1: bad feature '0:1'", 0) == 0);
  CHECK(refusal("1 :1\n").rfind("s.libsvm:1: bad feature ':1'", 0) == 0);
  CHECK(refusal("1 1\n").rfind("s.libsvm:1: bad feature '1'", 0) == 0);
  CHECK(refusal("1 1:nan\n") == "s.libsvm:1: bad value in '1:nan'");
  CHECK(refusal("1 1:inf\n") == "s.libsvm:1: bad value in '1:inf'");
  CHECK(refusal("1 1:1e39\n") == "s.libsvm:1: bad value in '1:1e39'");  // overflows float
  CHECK(refusal("1 1:2x\n") == "s.libsvm:1: bad value in '1:2x'");
  CHECK(refusal(std::string("1 1:2\0 2:1\n", 11)) == "s.libsvm:1: a NUL byte (not a text file?)");
}
