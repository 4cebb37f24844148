// The streamed JSON text of the read side: numbers round-trip exactly and are laid out as
// nlohmann::json::dump lays them out; strings are escaped as dump escapes them.

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "web/json_text.h"

namespace clearrig::web {
namespace {

std::string Number(double v) {
  std::string s;
  AppendNumber(s, v);
  return s;
}

TEST(JsonText, numbers_are_laid_out_like_nlohmann_dump) {
  const double values[] = {0.0,     -0.0,   0.5,     -2.5,  100.0,  1.0 / 3.0, 0.1 + 0.2,
                           1e-4,    1e-5,   1.5e-5,  1e15,  1e16,   123456.789, -1e21,
                           5e-324,  1e-310, 1.7976931348623157e308, 12345678901234567.0};
  for (double v : values) EXPECT_EQ(Number(v), nlohmann::json(v).dump()) << v;
}

TEST(JsonText, non_finite_numbers_are_null) {
  EXPECT_EQ(Number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(Number(-std::numeric_limits<double>::infinity()), "null");
}

TEST(JsonText, random_numbers_parse_back_to_the_same_bits_as_floats) {
  std::mt19937_64 gen(7);
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t bits = gen();
    double v;
    std::memcpy(&v, &bits, 8);
    if (!std::isfinite(v)) continue;
    const nlohmann::json back = nlohmann::json::parse(Number(v));
    ASSERT_TRUE(back.is_number_float()) << Number(v);
    ASSERT_EQ(back.get<double>(), v) << Number(v);
  }
}

TEST(JsonText, integers_and_strings_match_nlohmann_dump) {
  std::string s;
  AppendInt(s, std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(s, nlohmann::json(std::numeric_limits<std::int64_t>::min()).dump());
  for (const std::string text : {"cleared", "", "a\"b\\c", "tab\there\n", "\x01\x7f",
                                 "caf\xc3\xa9", "bad \xff utf8"}) {
    s.clear();
    AppendString(s, text);
    EXPECT_EQ(s, nlohmann::json(text).dump(-1, ' ', false,
                                           nlohmann::json::error_handler_t::replace));
  }
}

}  // namespace
}  // namespace clearrig::web
