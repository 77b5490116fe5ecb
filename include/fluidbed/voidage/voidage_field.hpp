// Cell voidage from transfer weights, with a documented floor for over-packed cells (SPEC §7 step 5):
//   eps_c = 1 - sum_p V_p w_pc / V_cell   [-]
// eps_c <= 1 by construction (weights and volumes are >= 0, so 1 minus a non-negative sum);
// a cell no particle touches is exactly 1. A cell whose eps_c falls below the floor is
// over-packed (overlapping spheres, or cells smaller than the particles): it is counted and
// reported, and its eps is raised to the floor, so that nothing downstream (rho = (eps rho)/eps,
// the 1/eps of the drag laws) divides by zero or by a negative number.
// Default floor 0.25: below the densest packing of equal spheres (1 - pi/sqrt(18) = 0.2595), so
// a healthy bed on the paper's grid (cells 3-8 diameters wide) never reaches it, and above
// eps = 0.217, below which explicit AB3 at the paper's dt = 3.25e-7 s turns unstable on the
// gas-side drag (beta/(eps rho_g) dt > 6/11 with Beetstra, docs/coupling.md).
// Tested in tests/unit/voidage/transfer_weights_test.cpp ("voidage field").
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <cmath>
#include <string>

namespace fluidbed::voidage {

struct VoidageFieldParams {
  real floor = 0.25;  // [-] smallest eps handed on; cells below are counted (0 < floor < 1)
  void validate() const { require_in_range("voidage floor", floor, 0.0, 1.0, true, true); }
};

struct VoidageReport {
  real min_voidage = 1.0;      // [-] smallest eps before the floor was applied
  Index min_cell = -1;         // cell where it occurs (-1: no particle)
  Index cells_below_floor = 0; // cells raised to the floor
  real floor = 0.25;           // [-] the floor used
  real solids_volume = 0.0;    // [m^3] sum_c sum_p V_p w_pc before the floor (= sum_p V_p)

  bool ok() const { return cells_below_floor == 0; }
  // For a scene that prefers to stop: RunAborted naming the worst cell.
  void require_none_below_floor(long long step) const {
    if (!ok())
      throw RunAborted(step, "cell " + std::to_string(min_cell), "voidage", min_voidage,
                       std::to_string(cells_below_floor) + " cell(s) below the voidage floor " + std::to_string(floor));
  }
};

// Fills eps (resized to the cell count) from the weights and the particle volumes [m^3].
inline VoidageReport voidage_field(const fluid::Grid& grid, const TransferWeights& weights, const ArrayX& particle_volume,
                                   ArrayX& eps, const VoidageFieldParams& params = {}) {
  params.validate();
  if (particle_volume.size() != weights.particle_count())
    throw InvalidParameter("particle volume count", static_cast<double>(particle_volume.size()),
                           "equal to the weights' particle count " + std::to_string(weights.particle_count()));
  const Index cells = grid.cell_count();
  ArrayX solids = ArrayX::Zero(cells);
  for (Index p = 0; p < weights.particle_count(); ++p) {
    if (!(particle_volume(p) > 0.0) || !std::isfinite(particle_volume(p)))
      throw InvalidParameter("volume of particle " + std::to_string(p), particle_volume(p), "(0, inf)");
    for (Index k = weights.begin(p); k < weights.end(p); ++k) {
      const Index c = weights.cell(k);
      if (c < 0 || c >= cells) throw InvalidParameter("transfer weight cell", static_cast<double>(c), "[0, cell count)");
      solids(c) += particle_volume(p) * weights.weight(k);
    }
  }
  const real inv_cell_volume = 1.0 / grid.cell_volume();
  eps.resize(cells);
  VoidageReport report;
  report.floor = params.floor;
  for (Index c = 0; c < cells; ++c) {
    report.solids_volume += solids(c);
    const real e = 1.0 - solids(c) * inv_cell_volume;
    if (e < report.min_voidage) {
      report.min_voidage = e;
      report.min_cell = c;
    }
    if (e < params.floor) {
      ++report.cells_below_floor;
      eps(c) = params.floor;
    } else {
      eps(c) = e;
    }
  }
  return report;
}

}  // namespace fluidbed::voidage
