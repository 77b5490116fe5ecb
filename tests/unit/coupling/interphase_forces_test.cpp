// Interphase force kernel (coupling/interphase_forces.hpp), one contract over every drag law:
// exact momentum balance between particles and gas, the sampled gas state, model A forces
// computed independently here, accumulation, and input checks.
#include <fluidbed/coupling/interphase_forces.hpp>
#include <fluidbed/drag/drag_law.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::coupling;
using fluid::Grid;

namespace {

struct Scene {
  Grid grid;
  Matrix3X position, velocity;
  ArrayX radius;
  voidage::TransferWeights weights;
  ArrayX eps, rho;
  Matrix3X u, grad_p;
  GasAtCells gas() const { return GasAtCells{&eps, &rho, &u, &grad_p, 1.8e-5, grid.cell_volume()}; }
};

// Random particles on a 3-D grid with one periodic axis, the voidage from their exact overlap,
// random gas velocity, density and pressure gradient per cell.
Scene random_scene(unsigned seed, Index n = 300) {
  Scene s;
  s.grid.cells = {6, 5, 4};
  s.grid.spacing = Vec3(0.45e-3, 0.6e-3, 0.5e-3);
  s.grid.periodic = {true, false, false};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1), sym(-1, 1);
  s.position.resize(3, n);
  s.velocity.resize(3, n);
  s.radius.resize(n);
  for (Index p = 0; p < n; ++p) {
    s.radius(p) = 60e-6 + 30e-6 * u01(rng);
    for (int a = 0; a < 3; ++a) s.position(a, p) = s.grid.origin[a] + s.grid.extent()[a] * u01(rng);
    s.velocity.col(p) = 0.05 * Vec3(sym(rng), sym(rng), sym(rng));
  }
  voidage::ExactOverlap{}.build(s.grid, s.position, s.radius, s.weights);
  voidage::voidage_field(s.grid, s.weights, voidage::sphere_volumes(s.radius), s.eps);
  const Index cells = s.grid.cell_count();
  s.rho.resize(cells);
  s.u.resize(3, cells);
  s.grad_p.resize(3, cells);
  for (Index c = 0; c < cells; ++c) {
    s.rho(c) = 1.13 * (1 + 0.01 * sym(rng));
    s.u.col(c) = Vec3(0.02 * sym(rng), 0.1 + 0.05 * sym(rng), 0.02 * sym(rng));
    s.grad_p.col(c) = Vec3(50 * sym(rng), -5900 + 200 * sym(rng), 50 * sym(rng));
  }
  return s;
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("interphase forces: momentum balance and model A forces", "[coupling]", drag::AllDragLaws) {
  INFO(TestType::name);
  const Scene s = random_scene(5);
  const Index n = s.radius.size(), cells = s.grid.cell_count();
  for (Index c = 0; c < cells; ++c) REQUIRE(s.eps(c) > 0.5);  // a dilute random scene, no floor involved
  const InterphaseForces<TestType> kernel;
  Matrix3X force = Matrix3X::Zero(3, n), cell_force = Matrix3X::Zero(3, cells);
  ParticleCouplingParts parts;
  kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force, cell_force, &parts);

  // Momentum: sum_p f_drag + V_cell sum_c cell_force_density = 0 to round-off. Each particle's
  // reaction is -w f over cells with sum w = 1 (to 1e-16), so the residual is ~1e-16 of the
  // summed magnitudes; 1e-13 leaves room for the 300-term sums.
  Vec3 particles = Vec3::Zero(), gas = Vec3::Zero();
  double magnitude = 0.0;
  for (Index p = 0; p < n; ++p) {
    particles += parts.drag.col(p);
    magnitude += parts.drag.col(p).norm();
  }
  for (Index c = 0; c < cells; ++c) gas += cell_force.col(c) * s.grid.cell_volume();
  CHECK((particles + gas).norm() <= 1e-13 * magnitude);
  CHECK(magnitude > 0.0);

  // Each particle's forces, recomputed here from the weights and SPEC §3.1/§4 by hand.
  const TestType law{};
  for (Index p = 0; p < n; ++p) {
    double solids = 0, rho = 0;
    Vec3 u = Vec3::Zero(), gp = Vec3::Zero();
    for (Index k = s.weights.begin(p); k < s.weights.end(p); ++k) {
      const Index c = s.weights.cell(k);
      const double w = s.weights.weight(k);
      solids += w * (1 - s.eps(c));
      rho += w * s.rho(c);
      u += w * s.u.col(c);
      gp += w * s.grad_p.col(c);
    }
    const double eps = 1 - solids, d = 2 * s.radius(p), vp = M_PI * d * d * d / 6;
    const Vec3 slip = u - s.velocity.col(p);
    const double re = rho * d * eps * slip.norm() / 1.8e-5;
    // f = V_p beta (u - v)/(1 - eps) with beta = beta* mu/d^2 (SPEC §3.1 "drag force on one particle").
    const Vec3 f_drag = vp * drag::beta(law, eps, re, 1.8e-5, d) * slip / (1 - eps);
    CHECK((parts.drag.col(p) - f_drag).norm() <= 1e-12 * f_drag.norm());
    CHECK((parts.pressure_gradient.col(p) + vp * gp).norm() <= 1e-14 * (vp * gp).norm());
    CHECK((force.col(p) - parts.drag.col(p) - parts.pressure_gradient.col(p)).norm() <= 1e-15 * force.col(p).norm());
    CHECK(parts.voidage(p) == Approx(eps).epsilon(1e-15));
    CHECK(parts.reynolds(p) == Approx(re).epsilon(1e-13));
  }
}

TEST_CASE("interphase forces accumulate and sample a uniform gas exactly", "[coupling]") {
  Scene s = random_scene(9, 50);
  s.eps.setConstant(0.4);
  s.rho.setConstant(1.13);
  s.u.colwise() = Vec3(0.0, 0.02, 0.0);
  s.grad_p.colwise() = Vec3(0.0, -5890.0, 0.0);
  s.velocity.setZero();
  const InterphaseForces<drag::Beetstra> kernel;
  const Index n = s.radius.size(), cells = s.grid.cell_count();
  Matrix3X force = Matrix3X::Constant(3, n, 1.0), cell_force = Matrix3X::Constant(3, cells, 2.0);
  ParticleCouplingParts parts;
  kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force, cell_force, &parts);
  for (Index p = 0; p < n; ++p) {
    const double d = 2 * s.radius(p);
    CHECK(parts.voidage(p) == Approx(0.4).epsilon(1e-15));
    CHECK((parts.gas_velocity.col(p) - Vec3(0, 0.02, 0)).norm() < 1e-17);
    // Pressure-gradient force is -V_p grad p: buoyancy-like, along +y here.
    CHECK(parts.pressure_gradient(1, p) == Approx(M_PI * d * d * d / 6 * 5890.0).epsilon(1e-14));
    CHECK(force(0, p) == Approx(1.0).epsilon(1e-14));  // added to what was there
  }
  double spread = 0.0;
  for (Index c = 0; c < cells; ++c) spread += (cell_force(1, c) - 2.0) * s.grid.cell_volume();
  double drag = 0.0;
  for (Index p = 0; p < n; ++p) drag += parts.drag(1, p);
  CHECK(spread == Approx(-drag).epsilon(1e-13));
}

TEST_CASE("interphase forces reject bad input", "[coupling]") {
  Scene s = random_scene(3, 20);
  const InterphaseForces<drag::WenYu> kernel;
  const Index n = s.radius.size(), cells = s.grid.cell_count();
  Matrix3X force = Matrix3X::Zero(3, n), cell_force = Matrix3X::Zero(3, cells);
  GasAtCells gas = s.gas();
  gas.viscosity = 0.0;
  CHECK_THROWS_AS(kernel.apply(s.weights, gas, s.velocity, s.radius, force, cell_force), InvalidParameter);
  gas = s.gas();
  gas.density = nullptr;
  CHECK_THROWS_AS(kernel.apply(s.weights, gas, s.velocity, s.radius, force, cell_force), InvalidParameter);
  Matrix3X short_force = Matrix3X::Zero(3, n - 1);
  CHECK_THROWS_AS(kernel.apply(s.weights, s.gas(), s.velocity, s.radius, short_force, cell_force), InvalidParameter);
  Matrix3X short_cells = Matrix3X::Zero(3, cells - 1);
  CHECK_THROWS_AS(kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force, short_cells), InvalidParameter);
  // A gas voidage outside (0, 1] reaches the drag law, which refuses it (no clamping).
  s.eps.setConstant(1.5);
  CHECK_THROWS_AS(kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force, cell_force), InvalidParameter);
}

// The gather and drag law run on OpenMP threads and the reaction is scattered afterwards in
// particle order, so two threads give the one-thread result bit for bit (the determinism and
// restart tests rely on sums that do not depend on the schedule); a drag-law failure inside the
// parallel loop still reaches the caller as the first failing particle's exception.
TEST_CASE("interphase forces: threads give the one-thread result bit for bit", "[coupling]") {
  const Index n = InterphaseForces<drag::Beetstra>::parallel_threshold + 500;
  Scene s = random_scene(21, n);
  s.eps.setConstant(0.45);  // any valid voidage will do
  const InterphaseForces<drag::Beetstra> kernel;
  const Index cells = s.grid.cell_count();
  Matrix3X force1 = Matrix3X::Zero(3, n), cells1 = Matrix3X::Zero(3, cells);
  Matrix3X force2 = Matrix3X::Zero(3, n), cells2 = Matrix3X::Zero(3, cells);
  ParticleCouplingParts parts1, parts2;
  kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force1, cells1, &parts1, 1);
  kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force2, cells2, &parts2, 2);
  CHECK(force1 == force2);
  CHECK(cells1 == cells2);
  CHECK(parts1.drag == parts2.drag);
  CHECK(parts1.reynolds.matrix() == parts2.reynolds.matrix());
  s.eps(cells / 2) = 1.5;  // outside (0, 1]: the drag law refuses it
  CHECK_THROWS_AS(kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force2, cells2, nullptr, 2), InvalidParameter);
}

// apply_held keeps the drag coefficients K_p of the last apply() and takes the new slip and
// pressure gradient: at an unchanged state it gives apply()'s result (to the few ulps by which
// the compiler's FMA contraction of the two loops may differ), and after the particles' velocities change, K_p (u - v_new) - V_p grad p with
// the old K_p, which parts.drag_coefficient exposes. Exact comparisons up to one rounding of
// each product: the reference below is evaluated with the same operations.
TEST_CASE("interphase forces: held drag coefficients", "[coupling]") {
  const Index n = 700;
  Scene s = random_scene(23, n);
  s.eps.setConstant(0.42);
  const InterphaseForces<drag::Beetstra> kernel;
  const Index cells = s.grid.cell_count();
  Matrix3X force1 = Matrix3X::Zero(3, n), cells1 = Matrix3X::Zero(3, cells);
  Matrix3X force2 = Matrix3X::Zero(3, n), cells2 = Matrix3X::Zero(3, cells);
  ParticleCouplingParts parts;
  kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force1, cells1, &parts, 1);
  REQUIRE(kernel.held_coefficients().size() == n);
  CHECK(kernel.held_coefficients().matrix() == parts.drag_coefficient.matrix());
  kernel.apply_held(s.weights, s.gas(), s.velocity, s.radius, force2, cells2, 2);
  const auto close = [](const Matrix3X& a, const Matrix3X& b) {
    double worst = 0.0;
    for (Index c = 0; c < a.cols(); ++c)
      for (int r = 0; r < 3; ++r) worst = std::max(worst, std::fabs(a(r, c) - b(r, c)) / (std::fabs(b(r, c)) + 1e-300));
    return worst;
  };
  CHECK(close(force2, force1) <= 1e-13);
  CHECK(close(cells2, cells1) <= 1e-13);

  // New particle velocities: the held K_p, not the one at the new Re.
  const Matrix3X old_velocity = s.velocity;
  s.velocity *= 1.7;
  Matrix3X held = Matrix3X::Zero(3, n), held_cells = Matrix3X::Zero(3, cells);
  kernel.apply_held(s.weights, s.gas(), s.velocity, s.radius, held, held_cells, 1);
  Vec3 total_drag = Vec3::Zero();
  for (Index p = 0; p < n; ++p) {
    const Vec3 f_drag = parts.drag_coefficient(p) * (parts.gas_velocity.col(p) - s.velocity.col(p));
    const Vec3 expected = f_drag + parts.pressure_gradient.col(p);
    for (int a = 0; a < 3; ++a) CHECK(held(a, p) == Approx(expected[a]).epsilon(1e-13).margin(1e-30));
    total_drag += f_drag;
  }
  // The reaction still balances the drag (momentum conserved to round-off).
  Vec3 reaction = Vec3::Zero();
  for (Index c = 0; c < cells; ++c) reaction += held_cells.col(c) * s.grid.cell_volume();
  for (int a = 0; a < 3; ++a) CHECK(reaction[a] == Approx(-total_drag[a]).epsilon(1e-12).margin(1e-25));
  // A kernel that holds nothing (or holds another count) evaluates the law: apply()'s result.
  const InterphaseForces<drag::Beetstra> fresh;
  Matrix3X force3 = Matrix3X::Zero(3, n), cells3 = Matrix3X::Zero(3, cells);
  Matrix3X force4 = Matrix3X::Zero(3, n), cells4 = Matrix3X::Zero(3, cells);
  fresh.apply_held(s.weights, s.gas(), old_velocity, s.radius, force3, cells3, 1);
  fresh.apply(s.weights, s.gas(), old_velocity, s.radius, force4, cells4, nullptr, 1);
  CHECK(force3 == force4);
}

// The reaction summed in blocks of particles (coupling/block_reaction.hpp): the same bits for 1,
// 2 and 3 threads, and the particle-major sum to round-off. Two layouts: a 2-D bed sorted by
// row as the DEM sorts its particles (narrow blocks of the smallest size), and random order (every
// block touches most cells: the blocks grow until the buffers are within a few copies of the cells).
TEST_CASE("interphase forces: the block-summed reaction is the particle-major sum, for any thread count", "[coupling]") {
  const Index n = InterphaseForces<drag::Beetstra>::parallel_threshold + 1000;  // the pass runs on threads
  for (const bool sorted : {true, false}) {
    Scene s = random_scene(31, n);
    s.grid.cells = {12, 40, 1};
    s.grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
    s.grid.periodic = {false, false, false};
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u01(0, 1), sym(-1, 1);
    for (Index p = 0; p < n; ++p)
      for (int a = 0; a < 3; ++a) {
        const real R = s.radius(p), L = s.grid.extent()[a];
        s.position(a, p) = a == 2 ? R + (L - 2 * R) * u01(rng) : L * u01(rng);
      }
    if (sorted) {  // by the row of the centre, then x (the DEM's cell order has y slowest)
      std::vector<Index> order(static_cast<std::size_t>(n));
      for (Index p = 0; p < n; ++p) order[static_cast<std::size_t>(p)] = p;
      const Matrix3X x = s.position;
      auto row = [&](Index p) { return std::floor(x(1, p) / 0.2e-3); };
      std::sort(order.begin(), order.end(), [&](Index a, Index b) {
        return std::make_pair(row(a), x(0, a)) < std::make_pair(row(b), x(0, b));
      });
      for (Index p = 0; p < n; ++p) s.position.col(p) = x.col(order[static_cast<std::size_t>(p)]);
    }
    voidage::ExactOverlap{}.build(s.grid, s.position, s.radius, s.weights);
    const Index cells = s.grid.cell_count();
    s.eps = ArrayX::Constant(cells, 0.45);
    s.rho = ArrayX::Constant(cells, 1.13);
    s.u.resize(3, cells);
    s.grad_p.resize(3, cells);
    Matrix3X start(3, cells);
    for (Index c = 0; c < cells; ++c) {
      s.u.col(c) = Vec3(0.02 * sym(rng), 0.1 + 0.05 * sym(rng), 0.02 * sym(rng));
      s.grad_p.col(c) = Vec3(50 * sym(rng), -5900 + 200 * sym(rng), 50 * sym(rng));
      start.col(c) = Vec3(sym(rng), sym(rng), sym(rng));
    }
    const InterphaseForces<drag::Beetstra> kernel;
    ParticleCouplingParts parts;
    Matrix3X force = Matrix3X::Zero(3, n), one = start;
    kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force, one, &parts, 1);
    // The particle-major sum, and the sum of the magnitudes of its terms per cell.
    const real inv_volume = 1.0 / s.grid.cell_volume();
    Matrix3X reference = start, magnitude = start.cwiseAbs();
    for (Index p = 0; p < n; ++p)
      for (Index k = s.weights.begin(p); k < s.weights.end(p); ++k)
        for (int a = 0; a < 3; ++a) {
          reference(a, s.weights.cell(k)) -= s.weights.weight(k) * inv_volume * parts.drag(a, p);
          magnitude(a, s.weights.cell(k)) += std::abs(s.weights.weight(k) * inv_volume * parts.drag(a, p));
        }
    // Another order of the same <= n additions per cell: each rounding is at most 2^-53 of a
    // partial sum, itself at most the magnitude, so n 2^-53 (~6e-13) bounds the difference.
    const Index block = kernel.reaction_blocks().block_size();
    INFO((sorted ? "sorted" : "random order") << " bed, block size " << block);
    CHECK((block == BlockReaction::smallest_block) == sorted);
    CHECK(((one - reference).cwiseAbs().array() <= 1e-12 * magnitude.array()).all());
    for (int threads : {2, 3}) {
      Matrix3X other = start, other_force = Matrix3X::Zero(3, n);
      kernel.apply(s.weights, s.gas(), s.velocity, s.radius, other_force, other, nullptr, threads);
      INFO("threads " << threads);
      CHECK(other == one);
      CHECK(other_force == force);
    }
  }
  // No particles: no blocks, and the cells are left as they were.
  voidage::TransferWeights none;
  none.clear(0);
  BlockReaction reaction;
  reaction.plan(none, 150, 2);
  CHECK(reaction.blocks() == 0);
  Matrix3X out = Matrix3X::Ones(3, 150);
  reaction.add_to(out.data());
  CHECK(out == Matrix3X::Ones(3, 150));
}

// BlockReaction's plan alone: sorted entries keep the smallest blocks; random ones grow them
// until the buffers hold at most buffer_cell_copies copies of the cells' sums.
TEST_CASE("block reaction plan: block size from the weights' cell ranges", "[coupling]") {
  const Index cells = 400, n = 20000;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<Index> any(0, cells - 1);
  voidage::TransferWeights sorted, shuffled;
  sorted.clear(n);
  shuffled.clear(n);
  for (Index p = 0; p < n; ++p) {
    const Index c = p * cells / n;  // particles in cell order, two entries each
    sorted.push(c, 0.7);
    sorted.push(std::min(c + 1, cells - 1), 0.3);
    sorted.close_particle();
    shuffled.push(any(rng), 0.7);
    shuffled.push(any(rng), 0.3);
    shuffled.close_particle();
  }
  for (int threads : {1, 2}) {
    BlockReaction a, b;
    a.plan(sorted, cells, threads);
    b.plan(shuffled, cells, threads);
    CHECK(a.block_size() == BlockReaction::smallest_block);
    CHECK(a.blocks() == (n + a.block_size() - 1) / a.block_size());
    CHECK(a.low_cell(1) == BlockReaction::smallest_block * cells / n);
    // Every random block spans nearly all cells: blocks <= buffer_cell_copies of them.
    CHECK(b.blocks() <= BlockReaction::buffer_cell_copies);
    CHECK(b.block_size() > BlockReaction::smallest_block);
    CHECK(a.plans(sorted, cells));
    CHECK_FALSE(a.plans(shuffled, cells));
    a.forget();
    CHECK_FALSE(a.plans(sorted, cells));
  }
}

// Weights changed in place (same object, same sizes) and announced with weights_changed(): the
// held path indexes them again, so its reaction is that of a kernel that never saw the old ones.
TEST_CASE("interphase forces: held coefficients with weights changed in place", "[coupling]") {
  const Index n = 400;
  Scene s = random_scene(41, n);
  const InterphaseForces<drag::Beetstra> kernel;
  const Index cells = s.grid.cell_count();
  Matrix3X force = Matrix3X::Zero(3, n), cell_force = Matrix3X::Zero(3, cells);
  kernel.apply(s.weights, s.gas(), s.velocity, s.radius, force, cell_force);
  // The same particles moved by one cell along the periodic x axis: other cells, same sizes.
  for (auto& c : s.weights.cells) {  // linear index i + nx (j + ny k): shift i by one, periodically
    const Index nx = s.grid.cells[0], i = c % nx;
    c += (i + 1) % nx - i;
  }
  kernel.weights_changed();
  Matrix3X held = Matrix3X::Zero(3, n), held_cells = Matrix3X::Zero(3, cells);
  kernel.apply_held(s.weights, s.gas(), s.velocity, s.radius, held, held_cells);
  const InterphaseForces<drag::Beetstra> other;
  other.set_held_coefficients(kernel.held_coefficients());
  Matrix3X expected = Matrix3X::Zero(3, n), expected_cells = Matrix3X::Zero(3, cells);
  other.apply_held(s.weights, s.gas(), s.velocity, s.radius, expected, expected_cells);
  CHECK(held == expected);
  CHECK(held_cells == expected_cells);
}
