// Checkpoint records of an Adams–Bashforth derivative history (ring buffer, head, depth, dt),
// so a restart continues with the same multistep coefficients and past rates bit for bit.
// Writer/Reader: io::CheckpointWriter/Reader or anything with their write/read calls. Used by
// MultistepMotion and GasSolver save_state/load_state; tested in tests/physics/restart_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/integrate/adams_bashforth.hpp>

#include <string>
#include <vector>

namespace fluidbed::integrate {

// The ring's record has the stored type's element size, so a float ring is refused by a double
// one (and the reverse) on load.
template <class Writer, int Order, class Stored>
void save_history(Writer& out, const std::string& name, const AdamsBashforth<Order, Stored>& history) {
  out.write(name + ".history", history.raw_history());
  out.write_value(name + ".head", history.raw_head());
  out.write_value(name + ".depth", history.history_depth());
  out.write_value(name + ".dt", history.raw_dt());
}

// The history must already have the saved block size (restore_raw checks it, head and depth).
template <class Reader, int Order, class Stored>
void load_history(Reader& in, const std::string& name, AdamsBashforth<Order, Stored>& history) {
  std::vector<Stored> values;
  in.read(name + ".history", values);
  const int head = in.template read_value<int>(name + ".head");
  const int depth = in.template read_value<int>(name + ".depth");
  const real dt = in.template read_value<real>(name + ".dt");
  require_in_range(name + ".depth", depth, 0, Order - 1);
  require_non_negative(name + ".dt", dt);
  history.restore_raw(values, head, depth, dt);
}

}  // namespace fluidbed::integrate
