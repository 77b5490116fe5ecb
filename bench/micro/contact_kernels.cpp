// Cost of ContactModel::evaluate() per contact for the presets, on a batch of contacts like a
// fluidized bed's (paper particles, d 150 um; overlaps up to 1 % of R; relative speeds ~0.05 m/s;
// dt 3.25e-7 s). Compares the paper's HertzMindlinTsuji with the null-role variants to show what
// friction (3 history reals, the rotation, the Coulomb cap) and damping cost. Batches of 4096
// (cache-resident) and 1M contacts (streaming geometry and history from memory), colliding
// (mostly sliding) and resting (sticking) contacts.
// Google Benchmark: items_per_second is contacts per second; ns_per_contact is its inverse
// (printed in seconds with an SI prefix, e.g. 25n = 25 ns).
#include <benchmark/benchmark.h>

#include <fluidbed/contact/contact_model.hpp>

#include <random>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::contact;

namespace {

// `speed` sets the relative contact velocities: 0.05 m/s (collisions: nearly all contacts
// end up sliding at mu = 0.1) or 1e-4 m/s, reversed every step (a resting bed: most stick).
std::vector<PairGeometry> contact_batch(std::size_t n, double speed) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double radius = 75e-6, mass = 1000.0 * 4.18879020478639 * radius * radius * radius;
  std::vector<PairGeometry> batch(n);
  for (auto& g : batch) {
    g.normal = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    g.overlap = 0.01 * radius * uniform(rng) + 1e-12;
    g.effective_radius = 0.5 * radius;
    g.effective_mass = 0.5 * mass;
    g.contact_velocity = speed * Vec3(gauss(rng), gauss(rng), gauss(rng));
  }
  return batch;
}

template <class Model>
Model make_model() {
  typename Model::Params p;
  if constexpr (std::is_same_v<typename Model::NormalRole, NormalHooke>) p.normal.stiffness = 700.0;
  return Model(p);
}

template <class Model>
void evaluate_batch(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const Model model = make_model<Model>();
  const auto c = model.coefficients(particles::mix(particles::paper_material(), particles::paper_material()));
  const bool resting = state.range(1) != 0;
  const std::vector<PairGeometry> batch = contact_batch(n, resting ? 1e-4 : 0.05);
  // Resting contacts vibrate: every other step sees the opposite velocities, so xi stays small.
  std::vector<PairGeometry> reversed = batch;
  for (auto& g : reversed) g.contact_velocity = -g.contact_velocity;
  bool flip = false;
  std::vector<double> history(n * static_cast<std::size_t>(Model::history_size > 0 ? Model::history_size : 1), 0.0);
  const double dt = 3.25e-7;
  for (auto _ : state) {
    const std::vector<PairGeometry>& current = resting && (flip = !flip) ? reversed : batch;
    Vec3 total_force = Vec3::Zero(), total_tangential = Vec3::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      double* h = Model::history_size > 0 ? history.data() + k * Model::history_size : nullptr;
      const ContactForce f = model.evaluate(current[k], c, h, dt);
      total_force += f.force;
      total_tangential += f.tangential;
    }
    benchmark::DoNotOptimize(total_force);
    benchmark::DoNotOptimize(total_tangential);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
  state.counters["ns_per_contact"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                             benchmark::Counter::kInvert);
  state.counters["history_reals"] = Model::history_size;
  // Fraction of contacts at the Coulomb limit after the timed steps.
  std::size_t sliding = 0;
  for (std::size_t k = 0; k < n && Model::has_friction; ++k) {
    double scratch[3] = {history[3 * k], history[3 * k + 1], history[3 * k + 2]};
    const ContactForce f = model.evaluate(batch[k], c, scratch, dt);
    const double normal = (f.force - f.tangential).norm();
    if (f.tangential.norm() >= 0.1 * normal * (1.0 - 1e-12)) ++sliding;
  }
  state.counters["sliding_fraction"] = static_cast<double>(sliding) / static_cast<double>(n);
}

}  // namespace

// Args: {batch size, regime 0 = colliding (0.05 m/s) / 1 = resting (1e-4 m/s)}.
#define FLUIDBED_CONTACT_ARGS ->Args({4096, 0})->Args({4096, 1})->Args({1 << 20, 0})
BENCHMARK_TEMPLATE(evaluate_batch, HertzMindlinTsuji) FLUIDBED_CONTACT_ARGS;
BENCHMARK_TEMPLATE(evaluate_batch, HertzFrictionless) FLUIDBED_CONTACT_ARGS;
BENCHMARK_TEMPLATE(evaluate_batch, HertzElastic) FLUIDBED_CONTACT_ARGS;
BENCHMARK_TEMPLATE(evaluate_batch, LinearSpringDashpot) FLUIDBED_CONTACT_ARGS;
BENCHMARK_TEMPLATE(evaluate_batch, LinearSpringDashpotFriction) FLUIDBED_CONTACT_ARGS;
