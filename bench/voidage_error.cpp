// Voidage run time against error on a fluidized bed of the paper's particles (SPEC §7;
// docs/coupling.md): a bed settled and fluidized in the sound-wave bed's narrow periodic column
// (exact-overlap voidage every step), then over `--steps` steps
//   (1) per scheme (ExactOverlap, Divided 3 x 10 points, Centroid): CPU ns per particle to build
//       the weights, and the cell-voidage error against ExactOverlap (max and RMS over cells with
//       particles, averaged over the sampled steps);
//   (2) updating the voidage only every k = 1, 2, 5, 10, 20 steps: the error of the held eps
//       against the every-step eps (max and RMS over cells, averaged over all steps), i.e. what
//       CoupledScene::Params::voidage_every = k hands the gas between updates.
// CPU time is process CPU time (std::clock). Prints figures and a final JSON line.
#include <fluidbed/io/options.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>
#include <fluidbed/voidage/centroid.hpp>
#include <fluidbed/voidage/divided.hpp>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <vector>

using namespace fluidbed;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Error {
  double max = 0.0, rms = 0.0;
  long long samples = 0;
  void add(const ArrayX& eps, const ArrayX& reference) {
    double worst = 0.0, sum = 0.0;
    Index cells = 0;
    for (Index c = 0; c < eps.size(); ++c) {
      if (reference[c] >= 1.0 && eps[c] >= 1.0) continue;  // no particle near: exact either way
      const double e = std::abs(eps[c] - reference[c]);
      worst = std::max(worst, e);
      sum += e * e;
      ++cells;
    }
    max += worst;
    rms += cells > 0 ? std::sqrt(sum / double(cells)) : 0.0;
    ++samples;
  }
  double mean_max() const { return samples ? max / double(samples) : 0.0; }
  double mean_rms() const { return samples ? rms / double(samples) : 0.0; }
};

template <class Scheme>
double build_eps(const Scheme& scheme, const fluid::Grid& grid, const particles::ParticleStore& p, ArrayX& eps,
                 voidage::TransferWeights& w, int repeat) {
  const double t0 = cpu_seconds();
  for (int r = 0; r < repeat; ++r) scheme.build(grid, p.position, p.radius, w);
  const double seconds = (cpu_seconds() - t0) / repeat;
  voidage::voidage_field(grid, w, voidage::sphere_volumes(p.radius), eps, voidage::VoidageFieldParams{1e-6});
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  io::Options opt("bench_voidage_error", "Voidage schemes and update interval against error on a fluidized bed.");
  opt.add_int("particles", 3000, "particles", 100);
  opt.add_int("cells_y", 40, "gas cell rows", 10, 100000);
  opt.add_real("velocity_factor", 2.0, "-", "inlet velocity / U_mf (0.0085 m/s)", 0.0, 100.0);
  opt.add_real("fluidize_time", 5e-3, "s", "gas-on time before the measurement", 1e-4, 10.0);
  opt.add_int("steps", 400, "measured steps", 20);
  opt.add_int("scheme_every", 20, "compare the schemes every k measured steps", 1);
  try {
    if (!opt.parse(argc, argv)) {
      std::printf("%s", opt.help().c_str());
      return 0;
    }
    scene::SoundWaveConfig config = scene::SoundWaveConfig::for_case("quick");
    config.particles = opt.integer("particles");
    config.cells_y = opt.integer("cells_y");
    config.velocity_factor = opt.real("velocity_factor");
    config.ramp_time = 1e-3;
    config.fluidize_time = std::max(opt.real("fluidize_time"), config.ramp_time);
    scene::SoundWaveBed<> study(config);
    io::Progress progress(true, 10.0);
    auto s = study.make_scene(study.settle(progress));
    study.fluidize(*s, progress);
    const fluid::Grid& grid = study.grid();
    const auto& p = s->particles();

    const long long steps = opt.integer("steps");
    const int intervals[] = {1, 2, 5, 10, 20};
    std::vector<ArrayX> history;  // eps of every measured step (voidage_every = 1)
    Error held[5], divided_error, centroid_error;
    double exact_seconds = 0.0, divided_seconds = 0.0, centroid_seconds = 0.0;
    long long scheme_samples = 0;
    double speed2 = 0.0;
    for (long long n = 0; n < steps; ++n) {
      s->step();
      history.push_back(s->gas().voidage());
      for (Index i = 0; i < p.size(); ++i) speed2 += p.velocity.col(i).squaredNorm() / double(p.size());
      for (int k = 0; k < 5; ++k) held[k].add(history[static_cast<std::size_t>((n / intervals[k]) * intervals[k])], history.back());
      if (n % opt.integer("scheme_every") == 0) {
        ArrayX exact, divided, centroid;
        voidage::TransferWeights w;
        exact_seconds += build_eps(voidage::ExactOverlap{}, grid, p, exact, w, 5);
        divided_seconds += build_eps(voidage::Divided{}, grid, p, divided, w, 5);
        centroid_seconds += build_eps(voidage::Centroid{}, grid, p, centroid, w, 5);
        divided_error.add(divided, exact);
        centroid_error.add(centroid, exact);
        ++scheme_samples;
      }
    }
    const double per = 1e9 / (double(scheme_samples) * double(p.size()));
    std::printf("fluidized bed: %lld particles, %lld x %lld cells, rms particle speed %.3e m/s, %lld steps of %.3g s\n",
                (long long)p.size(), (long long)grid.cells[0], (long long)grid.cells[1], std::sqrt(speed2 / double(steps)),
                steps, config.dt);
    std::printf("scheme        ns/particle  eps error vs exact: mean max  mean rms\n");
    std::printf("ExactOverlap  %10.1f  %22s  %8s\n", exact_seconds * per, "0", "0");
    std::printf("Divided 3x10  %10.1f  %22.3e  %8.3e\n", divided_seconds * per, divided_error.mean_max(), divided_error.mean_rms());
    std::printf("Centroid      %10.1f  %22.3e  %8.3e\n", centroid_seconds * per, centroid_error.mean_max(), centroid_error.mean_rms());
    std::printf("update every k steps: eps error vs every step (mean over steps of the max / rms over cells)\n");
    for (int k = 0; k < 5; ++k) std::printf("  k = %2d  max %.3e  rms %.3e\n", intervals[k], held[k].mean_max(), held[k].mean_rms());
    std::printf("{\"bench\": \"voidage_error\", \"particles\": %lld, \"cells\": %lld, \"steps\": %lld, \"exact_ns\": %.2f, "
                "\"divided_ns\": %.2f, \"centroid_ns\": %.2f, \"divided_err_max\": %.4e, \"divided_err_rms\": %.4e, "
                "\"centroid_err_max\": %.4e, \"centroid_err_rms\": %.4e",
                (long long)p.size(), (long long)grid.cell_count(), steps, exact_seconds * per, divided_seconds * per,
                centroid_seconds * per, divided_error.mean_max(), divided_error.mean_rms(), centroid_error.mean_max(),
                centroid_error.mean_rms());
    for (int k = 0; k < 5; ++k)
      std::printf(", \"every_%d_err_max\": %.4e, \"every_%d_err_rms\": %.4e", intervals[k], held[k].mean_max(), intervals[k],
                  held[k].mean_rms());
    std::printf("}\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_voidage_error: %s\n", e.what());
    return 2;
  }
}
