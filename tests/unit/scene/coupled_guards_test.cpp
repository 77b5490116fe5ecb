// Coupled-scene guards (scene/coupled_guards.hpp) on hand-built scene states: the drag
// relaxation rate against SPEC §6.3 and against coupling::TwoPhaseCell, the set-up refusal of
// an unstable explicit-drag dt with its opt-out, and the run-time check of every failure it
// names (step, cell or particle, value), with the last-snapshot hook.
#include <fluidbed/coupling/drag_relaxation.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/scene/coupled_guards.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace fluidbed;
using namespace fluidbed::scene;

namespace {

// The paper's gas and particles (SPEC Table 1): rho_g 1.13, mu 1.8e-5, d 150 um, rho_p 1000.
DragStiffnessInputs paper_inputs(const ArrayX& eps, const ArrayX& rho) {
  DragStiffnessInputs in;
  in.voidage = &eps;
  in.gas_density = &rho;
  return in;
}

// A 3 x 4 x 1 grid of gas at rest (rho 1.13, eps 0.5) and two particles at rest.
struct HandBuiltState {
  fluid::Grid grid;
  ArrayX voidage, conserved;
  particles::ParticleStore particles;
  voidage::VoidageReport report;
  HandBuiltState() {
    grid.cells = {3, 4, 1};
    grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
    const Index C = grid.cell_count();
    voidage = ArrayX::Constant(C, 0.5);
    conserved = ArrayX::Zero(4 * C);
    conserved.head(C) = 0.5 * 1.13;
    particles.resize(2);
    particles.set_sphere(0, Vec3(0.2e-3, 0.3e-3, 0.6e-3), 75e-6, 1000.0);
    particles.set_sphere(1, Vec3(0.9e-3, 1.5e-3, 0.6e-3), 75e-6, 1000.0);
    report.min_voidage = 0.5;
    report.min_cell = 0;
  }
  CoupledStateView view(long long step = 700) const {
    CoupledStateView v;
    v.step = step;
    v.grid = &grid;
    v.voidage = &voidage;
    v.conserved = &conserved;
    v.particles = &particles;
    v.report = &report;
    v.voidage_floor = 0.25;
    return v;
  }
};

// Runs the check, expects RunAborted, returns its message; counts the hook's calls.
std::string abort_message(const CoupledStateView& v, int& hook_calls, long long& hook_step) {
  CoupledRunGuard guard;
  guard.before_abort = [&](const RunAborted& e) {
    ++hook_calls;
    hook_step = e.step();
  };
  try {
    check_coupled_state(v, guard);
  } catch (const RunAborted& e) {
    return e.what();
  }
  return "no abort";
}

// A minimal scene exposing what the scene-level wrappers read.
struct FakeGas {
  const HandBuiltState* s;
  const fluid::Grid& grid() const { return s->grid; }
  const ArrayX& voidage() const { return s->voidage; }
  const ArrayX& conserved() const { return s->conserved; }
  void fill_density(ArrayX& out) const { out = s->conserved.head(s->grid.cell_count()) / s->voidage; }
};
struct FakeScene {
  using DragLaw = drag::Beetstra;
  struct Params {
    struct {
      real dt = 3.25e-7;
    } dem;
    real viscosity = 1.8e-5;
    voidage::VoidageFieldParams voidage{};
  };
  HandBuiltState state;
  Params p;
  long long steps = 0;
  FakeGas gas() const { return FakeGas{&state}; }
  const particles::ParticleStore& particles() const { return state.particles; }
  long long step_count() const { return steps; }
  const voidage::VoidageReport& voidage_report() const { return state.report; }
  const Params& params() const { return p; }
};

}  // namespace

TEST_CASE("drag relaxation rate: SPEC 6.3 at eps 0.4 and the TwoPhaseCell form", "[scene][guards]") {
  const drag::Beetstra law;
  for (double eps : {0.36, 0.40, 0.45, 0.9}) {
    INFO("eps = " << eps);
    DragStiffnessInputs in;
    const double slip = 0.02, re = drag::superficial_reynolds(1.13, 150e-6, eps, slip, 1.8e-5);
    const double rate = drag_relaxation_rate(law, eps, 1.13, re, in);
    // beta (1/(eps rho_g) + 1/((1-eps) rho_p)) written with drag::beta: the same number by other algebra.
    const double beta = drag::beta(law, eps, re, 1.8e-5, 150e-6);
    const coupling::TwoPhaseCell cell{eps * 1.13, (1 - eps) * 1000.0, beta};
    CHECK(rate == Approx(cell.relaxation_rate()).epsilon(1e-12));
  }
  // SPEC §6.3: beta/(eps rho_g) = 2.89e5 1/s at eps 0.4 (near Stokes; Re 0.04 at U_mf = 0.0085 m/s),
  // plus the particles' 218 1/s. SPEC gives 3 digits: 0.5 % covers the rounding.
  DragStiffnessInputs in;
  const double re = drag::superficial_reynolds(1.13, 150e-6, 0.4, 0.0085 / 0.4, 1.8e-5);
  CHECK(drag_relaxation_rate(law, 0.4, 1.13, re, in) == Approx(2.89e5 + 218).epsilon(5e-3));
  // eps = 1: no gas-side term (beta = 0); the particle's own Stokes rate 18 mu/(rho_p d^2) = 14.4 1/s stays.
  CHECK(drag_relaxation_rate(law, 1.0, 1.13, 0.0, in) == Approx(18 * 1.8e-5 / (1000 * 150e-6 * 150e-6)).epsilon(1e-9));
}

TEST_CASE("explicit drag dt guard: accepts the paper's dt, refuses above 6/11 of 1/lambda, opt-out", "[scene][guards]") {
  const drag::Beetstra law;
  ArrayX eps(4), rho = ArrayX::Constant(4, 1.13);
  eps << 1.0, 0.45, 0.36, 0.6;
  const DragStiffnessInputs in = paper_inputs(eps, rho);
  DragDtGuard guard;
  const DragStiffness s = stiffest_drag_cell(law, in, guard.slip_speed);
  CHECK(s.cell == 2);  // the densest cell is the stiffest
  CHECK(s.voidage == 0.36);
  CHECK_NOTHROW(check_dt_against_drag(3.25e-7, law, in, guard));  // SPEC §6.3: lambda dt ~ 0.13 at eps 0.36
  const double limit = guard.max_relaxation_number / s.rate;
  CHECK(3.25e-7 * s.rate == Approx(0.13).margin(0.03));
  CHECK_NOTHROW(check_dt_against_drag(0.999 * limit, law, in, guard));
  try {
    check_dt_against_drag(1.01 * limit, law, in, guard);
    FAIL("dt above the drag limit was accepted");
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    CHECK(e.parameter() == "dt");
    CHECK(what.find("cell 2") != std::string::npos);
    CHECK(what.find("drag_dt_guard.max_relaxation_number") != std::string::npos);
    CHECK(what.find("drag_dt_guard.enabled = false") != std::string::npos);
  }
  guard.enabled = false;
  CHECK_NOTHROW(check_dt_against_drag(1e-3, law, in, guard));
  // A gas state that was never set is bad input, not an infinite rate.
  ArrayX empty = ArrayX::Zero(4);
  DragDtGuard on;
  CHECK_THROWS_AS(check_dt_against_drag(3.25e-7, law, paper_inputs(eps, empty), on), InvalidParameter);
  on.max_relaxation_number = 0.0;
  CHECK_THROWS_AS(check_dt_against_drag(3.25e-7, law, in, on), InvalidParameter);
}

TEST_CASE("run-time check passes a healthy state and names each failure", "[scene][guards]") {
  HandBuiltState s;
  CoupledRunGuard guard;
  CHECK_NOTHROW(check_coupled_state(s.view(), guard));
  const Index C = s.grid.cell_count();
  struct Fault {
    const char* name;
    std::function<void(HandBuiltState&)> apply;
    const char* expect;
  };
  const Fault faults[] = {
      {"NaN momentum", [C](HandBuiltState& h) { h.conserved(2 * C + 5) = std::nan(""); }, "gas cell 5 (2,1,0), gas momentum y"},
      {"Inf mass", [](HandBuiltState& h) { h.conserved(7) = std::numeric_limits<double>::infinity(); }, "gas cell 7 (1,2,0), gas eps*rho"},
      {"negative density", [](HandBuiltState& h) { h.conserved(3) = -0.1; }, "gas cell 3 (0,1,0), gas density"},
      {"gas speed", [C](HandBuiltState& h) { h.conserved(C + 4) = 2000.0 * h.conserved(4); }, "gas cell 4 (1,1,0), gas speed"},
      {"eps above 1", [](HandBuiltState& h) { h.voidage(9) = 1.2; }, "gas cell 9 (0,3,0), voidage"},
      {"eps below floor", [](HandBuiltState& h) { h.voidage(1) = 0.2; }, "gas cell 1 (1,0,0), voidage"},
      {"raw eps below floor", [](HandBuiltState& h) { h.report.min_voidage = 0.1; h.report.min_cell = 6; }, "gas cell 6 (0,2,0), unfloored voidage"},
      {"particle speed", [](HandBuiltState& h) { h.particles.velocity(1, 1) = -60.0; }, "particle id 1, speed"},
      {"NaN velocity", [](HandBuiltState& h) { h.particles.velocity(2, 0) = std::nan(""); }, "particle id 0, velocity.z"},
      {"NaN position", [](HandBuiltState& h) { h.particles.position(0, 1) = std::nan(""); }, "particle id 1, position.x"},
  };
  for (const Fault& f : faults) {
    INFO(f.name);
    HandBuiltState h;
    f.apply(h);
    int calls = 0;
    long long hook_step = -1;
    const std::string what = abort_message(h.view(700), calls, hook_step);
    INFO(what);
    CHECK(what.find("run aborted at step 700") != std::string::npos);
    CHECK(what.find(f.expect) != std::string::npos);
    CHECK(calls == 1);
    CHECK(hook_step == 700);
  }
  // The raw-eps check can be switched off; a hook that throws does not hide the diagnostic.
  HandBuiltState h;
  h.report.min_voidage = 0.1;
  CoupledRunGuard lenient;
  lenient.abort_below_floor = false;
  CHECK_NOTHROW(check_coupled_state(h.view(), lenient));
  h.particles.velocity(0, 0) = 100.0;
  lenient.before_abort = [](const RunAborted&) { throw std::runtime_error("snapshot failed"); };
  CHECK_THROWS_AS(check_coupled_state(h.view(), lenient), RunAborted);
}

TEST_CASE("scene wrappers: every_steps cadence, the scene's floor, the set-up drag check", "[scene][guards]") {
  FakeScene scene;
  scene.state.particles.velocity(0, 1) = 80.0;  // a runaway particle
  CoupledRunGuard guard;
  guard.every_steps = 50;
  int calls = 0;
  guard.before_abort = [&](const RunAborted&) { ++calls; };
  scene.steps = 49;
  CHECK_NOTHROW(guard_coupled_step(scene, guard));  // not a check step
  scene.steps = 100;
  CHECK_THROWS_AS(guard_coupled_step(scene, guard), RunAborted);
  CHECK(calls == 1);
  guard.enabled = false;
  CHECK_NOTHROW(guard_coupled_step(scene, guard));
  // The floor comes from the scene's voidage params unless the guard sets one.
  FakeScene dense;
  dense.state.voidage(0) = 0.3;
  dense.p.voidage.floor = 0.35;
  CoupledRunGuard g;
  CHECK(coupled_state_view(dense, g).voidage_floor == 0.35);
  CHECK_THROWS_AS(check_coupled_state(coupled_state_view(dense, g), g), RunAborted);
  g.voidage_floor = 0.25;
  CHECK_NOTHROW(check_coupled_state(coupled_state_view(dense, g), g));
  // Set-up: eps 0.5 everywhere; the paper's dt passes, 10 us (lambda dt ~ 2) is refused.
  FakeScene s;
  CHECK_NOTHROW(check_coupled_dt(s, DragDtGuard{}));
  s.p.dem.dt = 1e-5;
  CHECK_THROWS_AS(check_coupled_dt(s, DragDtGuard{}), InvalidParameter);
  DragDtGuard off;
  off.enabled = false;
  CHECK_NOTHROW(check_coupled_dt(s, off));
}
