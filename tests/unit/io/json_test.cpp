// JSON values (io/json.hpp): writing, escaping, exact number round trips and strict parsing.
#include <fluidbed/io/json.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace fluidbed::io;

TEST_CASE("a summary-like document round-trips exactly", "[io][json]") {
  Json doc = Json::object();
  doc.set("case", "quick")
      .set("particles", 107800)
      .set("tau_s", 0.0035)
      .set("omega_rad_s", 640.5)
      .set("third", 1.0 / 3.0)
      .set("tiny", 4.9e-324)
      .set("converged", true)
      .set("missing", nullptr)
      .set("speed_of_sound_m_s", Json::object({{"from_omega", 19.98}, {"theory_eq2", 20.0645042356}}))
      .set("heights", Json::numbers(std::vector<double>{0.0003, 0.0009, 0.0015}));
  for (int indent : {-1, 0, 2}) {
    const Json back = parse_json(doc.dump(indent));
    CHECK(back["case"].as_string() == "quick");
    CHECK(back["particles"].as_number() == 107800.0);
    CHECK(back["third"].as_number() == 1.0 / 3.0);  // bit-exact through the shortest round-trip text
    CHECK(back["tiny"].as_number() == 4.9e-324);
    CHECK(back["converged"].as_bool());
    CHECK(back["missing"].is_null());
    CHECK(back["speed_of_sound_m_s"]["theory_eq2"].as_number() == 20.0645042356);
    CHECK(back["heights"][2].as_number() == 0.0015);
    CHECK(back.dump(indent) == doc.dump(indent));  // member order is kept
  }
  CHECK(doc.dump(-1).find('\n') == std::string::npos);
  CHECK(doc.dump(-1).rfind("{\"case\":\"quick\",\"particles\":107800,", 0) == 0);
  // set() replaces an existing key in place.
  doc.set("case", "1");
  CHECK(parse_json(doc.dump())["case"].as_string() == "1");
  CHECK(doc.members().front().first == "case");
}

TEST_CASE("strings are escaped and unescaped", "[io][json]") {
  const std::string tricky = "quote \" backslash \\ newline \n tab \t bell \x07 slash / e-acute \xC3\xA9";
  const std::string text = Json(tricky).dump(-1);
  CHECK(text.find('\n') == std::string::npos);
  CHECK(text.find("\\u0007") != std::string::npos);
  CHECK(parse_json(text).as_string() == tricky);
  CHECK(parse_json("\"\\u00e9\\ud83d\\ude00\\/\"").as_string() == "\xC3\xA9\xF0\x9F\x98\x80/");
}

TEST_CASE("non-finite numbers become null; malformed text is rejected", "[io][json]") {
  CHECK(Json(std::numeric_limits<double>::quiet_NaN()).dump(-1) == "null");
  CHECK(Json(-std::numeric_limits<double>::infinity()).dump(-1) == "null");
  for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "01", "1.", "-", "tru", "\"abc", "{\"a\":1} x", "[1 2]",
                          "\"\\x\"", "\"\x01\"", "nan", "{1:2}"})
    CHECK_THROWS_AS(parse_json(bad), JsonError);
  CHECK(parse_json(" [ -0.5e+2 , 0 , 1E3 ] ")[0].as_number() == -50.0);
  CHECK_THROWS_AS(parse_json("[1]")["key"], JsonError);
  CHECK_THROWS_AS(parse_json("1").as_string(), JsonError);
}

TEST_CASE("files are written and read", "[io][json]") {
  const std::string path = std::string(FLUIDBED_BINARY_DIR) + "/io_test_summary.json";
  write_json(path, Json::object({{"a", 1.5}, {"b", Json::array({Json("x"), Json(2)})}}));
  const Json back = read_json(path);
  CHECK(back["b"][0].as_string() == "x");
  CHECK(back["b"].size() == 2);
  CHECK_THROWS_AS(read_json(path + ".missing"), JsonError);
  CHECK_THROWS_AS(write_json("/nonexistent_dir/x.json", Json()), JsonError);
}
