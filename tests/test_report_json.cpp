#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "otl/core/random.hpp"
#include "otl/report/json.hpp"

using otl::report::Json;
using otl::report::json_number;
using otl::report::json_quote;
using otl::report::parse_json;
using otl::report::to_json;

namespace {

Json parse_ok(const std::string& text) {
  Json out;
  std::string error;
  INFO(text);
  REQUIRE(parse_json(text, out, error));
  return out;
}

bool parse_fails(const std::string& text) {
  Json out;
  std::string error;
  const bool ok = parse_json(text, out, error);
  if (!ok) CHECK(error.find("offset ") == 0);
  return !ok;
}

}  // namespace

TEST_CASE("json strings are escaped", "[report][json]") {
  CHECK(json_quote("plain") == "\"plain\"");
  CHECK(json_quote("a\"b\\c") == "\"a\\\"b\\\\c\"");
  CHECK(json_quote("line\nnext\ttab\r\b\f") == "\"line\\nnext\\ttab\\r\\b\\f\"");
  CHECK(json_quote(std::string("nul\0x\x01\x1f", 7)) == "\"nul\\u0000x\\u0001\\u001f\"");
  CHECK(json_quote("\xc3\xbc") == "\"\xc3\xbc\"");  // valid UTF-8 passes through
  CHECK(json_quote("bad \xff byte") == "\"bad \\ufffd byte\"");
  CHECK(json_quote("\xc0\xaf") == "\"\\ufffd\\ufffd\"");  // overlong '/'
  CHECK(json_quote("\xed\xa0\x80") == "\"\\ufffd\\ufffd\\ufffd\"");  // a surrogate in UTF-8
  // Whatever the bytes, the output parses back.
  for (int b = 0; b < 256; ++b) {
    const std::string s(1, static_cast<char>(b));
    CHECK(parse_ok(json_quote(s)).is_string());
  }
}

TEST_CASE("non-finite numbers become null", "[report][json]") {
  Json o = Json::object();
  o.set("nan", std::nan(""));
  o.set("inf", std::numeric_limits<double>::infinity());
  o.set("minus_inf", -std::numeric_limits<float>::infinity());
  o.set("one", 1.0);
  CHECK(to_json(o) == "{\n  \"nan\": null,\n  \"inf\": null,\n  \"minus_inf\": null,\n  \"one\": 1.0\n}\n");
}

TEST_CASE("nesting is pretty and reads back", "[report][json]") {
  Json confusion = Json::array();
  confusion.push(Json::array_of(std::vector<std::uint64_t>{5, 1, 0}));
  confusion.push(Json::array_of(std::vector<std::uint64_t>{2, 3, 0}));
  Json doc = Json::object();
  doc.set("frames", 154U);
  doc.set("name", "seq \"0000\"");
  doc.set("learned", Json::object().set("accuracy", 0.5).set("confusion", confusion));
  doc.set("empty_list", Json::array());
  doc.set("empty_object", Json::object());
  doc.set("flags", Json::array().push(true).push(false).push(nullptr).push(-3));
  const std::string text = to_json(doc);
  CHECK(text ==
        "{\n"
        "  \"frames\": 154,\n"
        "  \"name\": \"seq \\\"0000\\\"\",\n"
        "  \"learned\": {\n"
        "    \"accuracy\": 0.5,\n"
        "    \"confusion\": [\n"
        "      [5, 1, 0],\n"
        "      [2, 3, 0]\n"
        "    ]\n"
        "  },\n"
        "  \"empty_list\": [],\n"
        "  \"empty_object\": {},\n"
        "  \"flags\": [true, false, null, -3]\n"
        "}\n");
  const Json back = parse_ok(text);
  CHECK(back == doc);
  REQUIRE(back.find("learned") != nullptr);
  CHECK(back.find("learned")->find("confusion")->at(1).at(1).as_uint() == 3);
  CHECK(back.find("missing") == nullptr);
}

TEST_CASE("set replaces a key in place", "[report][json]") {
  Json o = Json::object();
  o.set("a", 1).set("b", 2).set("a", 3);
  REQUIRE(o.size() == 2);
  CHECK(o.key_at(0) == "a");
  CHECK(o.value_at(0).as_int() == 3);
}

TEST_CASE("numbers round-trip bit for bit", "[report][json]") {
  const double specials[] = {0.0, -0.0, 0.1, 1.0 / 3.0, 1e-300, 5e-324, 1.7976931348623157e308, -2.5e-8, 123456789.0, 1e21};
  for (double d : specials) {
    const std::string text = json_number(d);
    INFO(text);
    const Json back = parse_ok(text);
    CHECK(back.type() == Json::Type::real);
    const double value = back.as_double();
    CHECK(std::memcmp(&d, &value, sizeof d) == 0);
  }
  CHECK(json_number(0.1) == "0.1");
  CHECK(json_number(3.0) == "3.0");
  CHECK(json_number(-0.0) == "-0.0");
  otl::Pcg32 rng(2021, 8);
  int checked = 0;
  while (checked < 2000) {
    const std::uint64_t bits = (std::uint64_t{rng.next_u32()} << 32U) | rng.next_u32();
    double d = 0.0;
    std::memcpy(&d, &bits, sizeof d);
    if (!std::isfinite(d)) continue;
    ++checked;
    const double back = parse_ok(json_number(d)).as_double();
    if (std::memcmp(&d, &back, sizeof d) != 0) FAIL("no round trip for " << json_number(d));
  }
  // Integers are exact at both ends of their ranges.
  const std::uint64_t big = std::numeric_limits<std::uint64_t>::max();
  const std::int64_t small = std::numeric_limits<std::int64_t>::min();
  CHECK(parse_ok(to_json(Json(big))).as_uint() == big);
  CHECK(parse_ok(to_json(Json(small))).as_int() == small);
  CHECK(parse_ok("18446744073709551616").type() == Json::Type::real);  // beyond uint64
}

TEST_CASE("the reader decodes escapes and rejects bad documents", "[report][json]") {
  CHECK(parse_ok("\"\\u00fc\\ud83d\\ude00\\/\"").as_string() == "\xc3\xbc\xf0\x9f\x98\x80/");
  CHECK(parse_ok(" [ 1 , -0.5e2 ] ").at(1).as_double() == -50.0);
  const char* bad[] = {"",          "[1,]",      "{\"a\":1,}", "{a:1}",   "01",         "1.",     "-",
                       "[1 2]",     "\"abc",     "\"\\x\"",    "\"\\ud800\"", "\"\x01\"", "nul",    "[1]]",
                       "{\"a\" 1}", "\"\xff\"", "1e",        "+1",      "[\"\\u12G4\"]"};
  for (const char* text : bad) {
    INFO(text);
    CHECK(parse_fails(text));
  }
  CHECK(parse_fails(std::string(600, '[') + std::string(600, ']')));  // depth limit
  CHECK_FALSE(parse_fails(std::string(500, '[') + std::string(500, ']')));
}
