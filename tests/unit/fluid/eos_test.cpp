// Isothermal ideal gas: the sound speed of SPEC §9 and bad input.
#include <fluidbed/fluid/eos.hpp>

#include <catch2/catch.hpp>

using fluidbed::InvalidParameter;
using fluidbed::fluid::IsothermalIdealGas;

TEST_CASE("isothermal sound speed is sqrt(R T) = 292.52 m/s at 298.15 K", "[fluid][eos]") {
  const IsothermalIdealGas gas;
  // SPEC §9: sqrt(287 * 298.15) = 292.52 m/s (rounded to 0.01 m/s there).
  CHECK(gas.sound_speed() == Approx(292.52).margin(0.005));
  CHECK(gas.sound_speed_squared() == Approx(287.0 * 298.15).epsilon(1e-15));
  // p = rho R T: the paper's 1.13 kg/m^3 at 298.15 K is 0.9669 bar (SPEC §0 item 10).
  CHECK(gas.pressure(1.13) == Approx(0.9669e5).epsilon(1e-4));
  CHECK(gas.density(gas.pressure(1.13)) == Approx(1.13).epsilon(1e-15));
}

TEST_CASE("isothermal gas rejects non-positive temperature and gas constant", "[fluid][eos]") {
  CHECK_THROWS_AS(IsothermalIdealGas({0.0, 287.0}), InvalidParameter);
  CHECK_THROWS_AS(IsothermalIdealGas({-1.0, 287.0}), InvalidParameter);
  CHECK_THROWS_AS(IsothermalIdealGas({298.15, 0.0}), InvalidParameter);
  CHECK_THROWS_WITH(IsothermalIdealGas({-5.0, 287.0}), Catch::Contains("eos.temperature") && Catch::Contains("-5"));
}
