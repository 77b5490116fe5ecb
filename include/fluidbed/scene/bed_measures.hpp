// Measures of a particle bed: height (from the solids-fraction profile), bulk solid fraction,
// kinetic energy per particle. Gravity is along -y. Tested in tests/unit/scene/bed_measures_test.cpp.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/particles/particle_store.hpp>
#include <fluidbed/search/domain.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace fluidbed::scene {

struct BedProfile {
  std::vector<real> slab_centre;     // [m]
  std::vector<real> solid_fraction;  // [-], particle volume (centre binning) / slab volume
  real slab_thickness = 0.0;         // [m]
};

// Solids fraction in horizontal slabs, each particle's volume booked to the slab of its centre.
inline BedProfile solid_fraction_profile(const particles::ParticleStore& p, const search::Domain& domain,
                                         real slab_thickness) {
  require_positive("slab_thickness", slab_thickness);
  BedProfile out;
  out.slab_thickness = slab_thickness;
  const Vec3 length = domain.length();
  const Index slabs = std::max<Index>(1, static_cast<Index>(std::ceil(length[1] / slab_thickness)));
  out.solid_fraction.assign(static_cast<std::size_t>(slabs), 0.0);
  for (Index s = 0; s < slabs; ++s) out.slab_centre.push_back(domain.lower[1] + (real(s) + 0.5) * slab_thickness);
  const real slab_volume = slab_thickness * length[0] * length[2];
  for (Index i = 0; i < p.size(); ++i) {
    Index s = static_cast<Index>(std::floor((p.position(1, i) - domain.lower[1]) / slab_thickness));
    s = std::clamp<Index>(s, 0, slabs - 1);
    out.solid_fraction[static_cast<std::size_t>(s)] += sphere_volume(p.radius(i)) / slab_volume;
  }
  return out;
}

struct BedSummary {
  real height = 0.0;               // [m] above domain.lower.y, where the profile falls to half the bulk value
  real bulk_solid_fraction = 0.0;  // [-] mean over the lower 20–80 % of the bed height
  real voidage = 1.0;              // 1 - bulk_solid_fraction
};

// The bed surface is where the slab solid fraction first drops below half of the bulk value
// (linear interpolation between slabs); the bulk value is the median of the slabs below the
// 90th percentile of particle heights. Slabs of two mean diameters smooth the layering near walls.
inline BedSummary summarize_bed(const particles::ParticleStore& p, const search::Domain& domain) {
  BedSummary out;
  if (p.size() == 0) return out;
  const real diameter = 2.0 * p.radius.mean();
  const BedProfile profile = solid_fraction_profile(p, domain, 2.0 * diameter);
  std::vector<real> heights(static_cast<std::size_t>(p.size()));
  for (Index i = 0; i < p.size(); ++i) heights[static_cast<std::size_t>(i)] = p.position(1, i);
  std::nth_element(heights.begin(), heights.begin() + static_cast<long>(0.9 * (heights.size() - 1)), heights.end());
  const real top90 = heights[static_cast<std::size_t>(0.9 * (heights.size() - 1))];
  std::vector<real> bulk;
  for (std::size_t s = 0; s < profile.slab_centre.size(); ++s) {
    const real z = profile.slab_centre[s] - domain.lower[1];
    if (z > 0.2 * (top90 - domain.lower[1]) && z < 0.8 * (top90 - domain.lower[1])) bulk.push_back(profile.solid_fraction[s]);
  }
  if (bulk.empty()) bulk.push_back(*std::max_element(profile.solid_fraction.begin(), profile.solid_fraction.end()));
  std::nth_element(bulk.begin(), bulk.begin() + static_cast<long>(bulk.size() / 2), bulk.end());
  out.bulk_solid_fraction = bulk[bulk.size() / 2];
  out.voidage = 1.0 - out.bulk_solid_fraction;
  const real half = 0.5 * out.bulk_solid_fraction;
  // Walk down from the top to the first slab above half, interpolate the crossing.
  out.height = 0.0;
  for (std::size_t s = profile.slab_centre.size(); s-- > 1;) {
    if (profile.solid_fraction[s - 1] >= half && profile.solid_fraction[s] < half) {
      const real f0 = profile.solid_fraction[s - 1], f1 = profile.solid_fraction[s];
      const real y = profile.slab_centre[s - 1] + (f0 - half) / (f0 - f1) * profile.slab_thickness;
      out.height = y - domain.lower[1];
      break;
    }
  }
  return out;
}

inline real mean_kinetic_energy(const particles::ParticleStore& p) {
  real e = 0.0;
  for (Index i = 0; i < p.size(); ++i) e += 0.5 * p.mass(i) * p.velocity.col(i).squaredNorm();
  return p.size() > 0 ? e / real(p.size()) : 0.0;
}

inline real rms_speed(const particles::ParticleStore& p) {
  real s = 0.0;
  for (Index i = 0; i < p.size(); ++i) s += p.velocity.col(i).squaredNorm();
  return p.size() > 0 ? std::sqrt(s / real(p.size())) : 0.0;
}

}  // namespace fluidbed::scene
