// Checkpoint records round-trip bit for bit, and mismatches are reported by name.
#include <fluidbed/io/checkpoint.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace fluidbed::io;

TEST_CASE("checkpoint round trip and mismatch messages", "[io]") {
  const std::string path = std::string(FLUIDBED_BINARY_DIR) + "/checkpoint_test.bin";
  std::vector<double> a{1.0 / 3.0, -0.0, 1e-300, std::nextafter(1.0, 2.0)};
  std::vector<std::int64_t> b{1, -2, 3};
  {
    CheckpointWriter w(path);
    w.write("a", a);
    w.write("b", b);
    w.write_value("step", 42LL);
    w.close();
  }
  {
    CheckpointReader r(path);
    std::vector<double> a2;
    std::vector<std::int64_t> b2;
    r.read("a", a2);
    r.read("b", b2);
    CHECK(r.read_value<long long>("step") == 42);
    REQUIRE(a2.size() == a.size());
    for (std::size_t i = 0; i < a.size(); ++i) CHECK(std::memcmp(&a[i], &a2[i], sizeof(double)) == 0);
    CHECK(b2 == b);
  }
  {
    CheckpointReader r(path);
    std::vector<double> x;
    CHECK_THROWS_WITH(r.read("positions", x), Catch::Contains("expected record 'positions', found 'a'"));
  }
  {
    CheckpointReader r(path);
    double fixed[3];
    CHECK_THROWS_WITH(r.read("a", fixed, 3), Catch::Contains("holds 4 values, expected 3"));
  }
  CHECK_THROWS_AS(CheckpointReader(path + ".missing"), CheckpointError);
  std::remove(path.c_str());
}
