// Transfer weights of any voidage scheme built on several OpenMP threads. Each thread builds the
// weights of one contiguous range of particles with Scheme::build_range into its own part; the
// parts are then joined in particle order. A particle's weights do not depend on the others', so
// the result is the same bit for bit as Scheme::build for any thread count. A scheme without
// build_range is built by Scheme::build on one thread.
// Tested in tests/unit/voidage/transfer_weights_test.cpp (threads give the one-thread weights).
#pragma once

#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/grid.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <algorithm>
#include <cstddef>
#include <exception>
#include <type_traits>
#include <vector>

namespace fluidbed::voidage {

template <class Scheme, class = void>
struct HasBuildRange : std::false_type {};
template <class Scheme>
struct HasBuildRange<Scheme, std::void_t<decltype(std::declval<const Scheme&>().build_range(
                                 std::declval<const fluid::Grid&>(), std::declval<const Matrix3X&>(),
                                 std::declval<const ArrayX&>(), Index(), Index(), std::declval<TransferWeights&>()))>>
    : std::true_type {};

class ThreadedWeightBuilder {
 public:
  // Fewer particles than this: one thread (starting the team costs more than it saves).
  static constexpr Index parallel_threshold = 4000;

  template <class Scheme>
  void build(const Scheme& scheme, const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius,
             TransferWeights& out, int threads) {
    const Index n = radius.size();
    if constexpr (HasBuildRange<Scheme>::value) {
      if (threads > 1 && n >= parallel_threshold) {
        build_parallel(scheme, grid, position, radius, out, threads);
        return;
      }
    }
    scheme.build(grid, position, radius, out);
  }

 private:
  template <class Scheme>
  void build_parallel(const Scheme& scheme, const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius,
                      TransferWeights& out, int threads) {
    const Index n = radius.size();
    detail::check_inputs(grid, position, radius);
    parts_.resize(static_cast<std::size_t>(threads));
    std::vector<std::exception_ptr> failure(static_cast<std::size_t>(threads));
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(threads)
#endif
    for (int t = 0; t < threads; ++t) {
      const Index begin = n * t / threads, end = n * (t + 1) / threads;
      TransferWeights& part = parts_[static_cast<std::size_t>(t)].weights;
      try {  // an exception must not leave an OpenMP region: the lowest range's is rethrown below
        part.clear(end - begin);
        scheme.build_range(grid, position, radius, begin, end, part);
      } catch (...) {
        failure[static_cast<std::size_t>(t)] = std::current_exception();
      }
    }
    for (const auto& f : failure)
      if (f) std::rethrow_exception(f);
    // Join: out = the parts one after the other, offsets shifted by the weights before them;
    // each thread copies its own part (107,800 particles, 2 threads: 4.2 ms per build, 6.5 with
    // a serial copy).
    std::vector<std::size_t> first_particle(parts_.size()), first_weight(parts_.size());
    std::size_t particles = 0, weights = 0;
    for (std::size_t t = 0; t < parts_.size(); ++t) {
      first_particle[t] = particles;
      first_weight[t] = weights;
      particles += parts_[t].weights.offsets.size() - 1;
      weights += parts_[t].weights.cells.size();
    }
    check_weight_count(weights);
    out.offsets.resize(particles + 1);
    out.cells.resize(weights);
    out.weights.resize(weights);
    out.offsets[0] = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(threads)
#endif
    for (int t = 0; t < threads; ++t) {
      const TransferWeights& part = parts_[static_cast<std::size_t>(t)].weights;
      const std::size_t p0 = first_particle[static_cast<std::size_t>(t)], k0 = first_weight[static_cast<std::size_t>(t)];
      for (std::size_t p = 1; p < part.offsets.size(); ++p) out.offsets[p0 + p] = static_cast<WeightIndex>(k0) + part.offsets[p];
      std::copy(part.cells.begin(), part.cells.end(), out.cells.begin() + static_cast<std::ptrdiff_t>(k0));
      std::copy(part.weights.begin(), part.weights.end(), out.weights.begin() + static_cast<std::ptrdiff_t>(k0));
    }
  }

  // One per thread, kept between builds (no allocation once warm). Each on its own cache lines:
  // adjacent parts made every push_back of one thread invalidate the other's vector ends, and
  // two threads took 1.4x the time of one (107,800 particles).
  struct alignas(64) Part {
    TransferWeights weights;
  };
  std::vector<Part> parts_;
};

}  // namespace fluidbed::voidage
