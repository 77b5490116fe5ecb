// The composer: traits of the null roles (they cost nothing), the evaluation order, the
// contract every preset keeps, and validation.
#include <catch2/catch.hpp>

#include <fluidbed/contact/contact_model.hpp>

#include <array>
#include <cmath>
#include <random>
#include <type_traits>

using namespace fluidbed;
using namespace fluidbed::contact;

// Null roles: no history, no rotation, and their Coefficients fold away completely.
static_assert(HertzMindlinTsuji::history_size == 3 && HertzMindlinTsuji::needs_rotation);
static_assert(HertzFrictionless::history_size == 0 && !HertzFrictionless::needs_rotation);
static_assert(LinearSpringDashpot::history_size == 0 && !LinearSpringDashpot::needs_rotation);
static_assert(LinearSpringDashpotFriction::history_size == 3 && LinearSpringDashpotFriction::needs_rotation);
static_assert(!DampingNone::enabled && !TangentialNone::enabled && std::is_empty_v<DampingNone::Coefficients> &&
              std::is_empty_v<TangentialNone::Coefficients>);
static_assert(sizeof(HertzElastic::Coefficients) == sizeof(NormalHertz::Coefficients));
static_assert(sizeof(HertzFrictionless::Coefficients) ==
              sizeof(NormalHertz::Coefficients) + sizeof(DampingTsuji::Coefficients));
static_assert(sizeof(LinearSpringDashpot::Coefficients) ==
              sizeof(NormalHooke::Coefficients) + sizeof(DampingLinear::Coefficients));
static_assert(sizeof(HertzMindlinTsuji::Coefficients) == sizeof(NormalHertz::Coefficients) +
                                                             sizeof(DampingTsuji::Coefficients) +
                                                             sizeof(TangentialMindlin::Coefficients));
static_assert(std::is_trivially_copyable_v<HertzMindlinTsuji::Coefficients>);

namespace {
particles::PairMaterial paper_pair() { return particles::mix(particles::paper_material(), particles::paper_material()); }

template <class Model>
Model make_model() {
  typename Model::Params p;
  if constexpr (std::is_same_v<typename Model::NormalRole, NormalHooke>) p.normal.stiffness = 500.0;
  return Model(p);
}
}  // namespace

TEST_CASE("traits are visible at run time too", "[contact][model]") {
  CHECK(HertzMindlinTsuji::history_size == 3);
  CHECK(HertzFrictionless::history_size == 0);
  CHECK(sizeof(HertzFrictionless::Coefficients) < sizeof(HertzMindlinTsuji::Coefficients));
}

TEMPLATE_TEST_CASE("every preset keeps the force contract", "[contact][model]", HertzMindlinTsuji, HertzFrictionless,
                   HertzElastic, LinearSpringDashpot, LinearSpringDashpotFriction, LinearSpringDashpotMindlin) {
  const TestType model = make_model<TestType>();
  const auto c = model.coefficients(paper_pair());
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    PairGeometry g;
    g.normal = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    g.overlap = 1e-8 + 1e-6 * uniform(rng);
    g.effective_radius = 3.75e-5;
    g.effective_mass = 8.8e-10;
    g.contact_velocity = 0.1 * Vec3(gauss(rng), gauss(rng), gauss(rng));
    std::array<double, 3> history{};
    double* h = TestType::history_size > 0 ? history.data() : nullptr;  // frictionless models take nullptr
    const ContactForce f = model.evaluate(g, c, h, 3e-8);
    const Vec3 normal_part = f.force - f.tangential;
    // Normal part along n, tangential part perpendicular (round-off of O(|F|) terms).
    CHECK(normal_part.cross(g.normal).norm() <= 1e-12 * f.force.norm());
    CHECK(std::abs(f.tangential.dot(g.normal)) <= 1e-12 * f.force.norm());
    // Coulomb: |F_t| <= mu |F_n| (mu = 0.1 for the paper's particles).
    CHECK(f.tangential.norm() <= 0.1 * normal_part.norm() * (1.0 + 1e-12));
    if constexpr (!TestType::has_damping) CHECK(normal_part.dot(g.normal) < 0.0);  // elastic: always repulsive
    if constexpr (!TestType::has_friction) CHECK(f.tangential.norm() == 0.0);
  }
  // Bad pairs are rejected whatever the roles (e in (0,1], mu >= 0).
  particles::PairMaterial bad = paper_pair();
  bad.restitution = 0.0;
  CHECK_THROWS_AS(model.coefficients(bad), InvalidParameter);
  bad = paper_pair();
  bad.friction = -0.1;
  CHECK_THROWS_AS(model.coefficients(bad), InvalidParameter);
  CHECK(model.contact_time(c, 3.75e-5, 8.8e-10, 0.1) > 0.0);
}

TEST_CASE("evaluation order: the Coulomb cap uses the damped normal force", "[contact][model]") {
  // Same geometry, approaching vs separating: the dashpot changes F_n, and a sliding F_t follows
  // mu |F_n| of the total normal force, not of the elastic part.
  const HertzMindlinTsuji model;
  particles::PairMaterial pair = paper_pair();
  pair.restitution = 0.5;
  const auto c = model.coefficients(pair);
  for (double approach : {0.05, -0.05}) {
    PairGeometry g;
    g.normal = Vec3::UnitX();
    g.overlap = 2e-7;
    g.effective_radius = 3.75e-5;
    g.effective_mass = 8.8e-10;
    g.contact_velocity = Vec3(approach, 5.0, 0.0);  // fast sliding
    std::array<double, 3> history{};
    const ContactForce f = model.evaluate(g, c, history.data(), 3e-8);
    const double normal_force = -(f.force - f.tangential).dot(g.normal);
    const double elastic = (4.0 / 3.0) * pair.effective_young_modulus * std::sqrt(3.75e-5 * 2e-7) * 2e-7;
    CHECK(std::abs(normal_force - elastic) > 0.05 * elastic);  // the dashpot matters here
    CHECK(f.tangential.norm() == Approx(0.1 * std::abs(normal_force)).epsilon(1e-13));
  }
}

TEST_CASE("ContactModel validates its parameters and pairs", "[contact][model]") {
  LinearSpringDashpot::Params p;  // stiffness left at 0
  CHECK_THROWS_AS(LinearSpringDashpot(p), InvalidParameter);
  CHECK_THROWS_AS(LinearSpringDashpot().coefficients(paper_pair()), InvalidParameter);
  particles::PairMaterial pair = paper_pair();
  pair.effective_shear_modulus = 0.0;
  CHECK_THROWS_AS(HertzMindlinTsuji().coefficients(pair), InvalidParameter);
  CHECK_NOTHROW(HertzFrictionless().coefficients(pair));  // G* unused without friction
  pair = paper_pair();
  pair.restitution = std::nan("");
  CHECK_THROWS_AS(HertzFrictionless().coefficients(pair), InvalidParameter);
  HertzMindlinTsuji::Params bad_dashpot;
  bad_dashpot.tangential.dashpot = static_cast<TangentialDashpot>(7);
  CHECK_THROWS_AS(HertzMindlinTsuji(bad_dashpot), InvalidParameter);
}
