// Named recipes: the policy sets that drivers instantiate. A recipe is a struct of aliases;
// only drivers and tests name concrete scenes (never the full product of policies).
#pragma once

#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/integrate/motion.hpp>
#include <fluidbed/search/verlet_list.hpp>

namespace fluidbed::scene {

// The paper's particles: Hertz + Tsuji damping + Mindlin–Tsuji friction, Verlet list, AB3, box walls.
// The tangential history is stored as float (the law runs in double): 53 B per particle less and
// about 5 % faster on one core, for a change of at most ~1e-6 relative in an impact's tangential
// rebound and spin (tests/physics/float_storage_test.cpp; docs/performance.md, "Session 6").
// PaperDemRecipeDoubleHistory stores it as double.
// AB3 keeps its past rates (v, F/m, T/I) as float (the sum runs in double): 72 B per particle
// less and 2-6 % faster, for at most ~1e-7 relative in an impact's rebound velocity and spin
// (tests/physics/float_storage_test.cpp; docs/performance.md, "Session 8"). PaperDemRecipeDoubleRing
// keeps them as double.
struct PaperDemRecipe {
  using contact_model = contact::HertzMindlinTsuji;
  using broad_phase = search::VerletList;
  using motion = integrate::AB3FloatRingMotion;
  using history_real = float;
  static constexpr bool walls = true;
};

// The same without friction: no contact history and no rotation are stored or integrated.
struct FrictionlessDemRecipe {
  using contact_model = contact::HertzFrictionless;
  using broad_phase = search::VerletList;
  using motion = integrate::AB3Motion;
  static constexpr bool walls = true;
};

// Swap one policy of a recipe (e.g. the integrator) without writing a new recipe.
template <class Base, class Motion>
struct WithMotion : Base {
  using motion = Motion;
};
template <class Base, class ContactModel>
struct WithContactModel : Base {
  using contact_model = ContactModel;
};
template <class Base, bool Walls>
struct WithWalls : Base {
  static constexpr bool walls = Walls;
};
// Store the tangential contact history as T (float or double; a recipe that names no
// `history_real` stores `real`). The contact law still runs in `real`: only the spring's
// stored elongation is rounded, once per step, to T's precision. float halves the largest
// memory stream of the pair loop (docs/performance.md, "Session 6").
template <class Base, class T>
struct WithHistoryReal : Base {
  using history_real = T;
};

// The paper's recipe with the history stored as double (the reference for the float default).
using PaperDemRecipeDoubleHistory = WithHistoryReal<PaperDemRecipe, double>;
// The paper's recipe with AB3's past rates stored as double (the reference for the float ring).
using PaperDemRecipeDoubleRing = WithMotion<PaperDemRecipe, integrate::AB3Motion>;

}  // namespace fluidbed::scene
