// The function attribute for loops that the compiler must vectorise (the pair and wall kernels,
// the drag law over runs of particles, the branch-free exp and log they call).
// - No math errno: a sqrt that may set errno keeps a loop scalar and adds a branch per sqrt;
//   the arguments there are never negative, so no errno is lost.
// - No trapping math: GCC sinks guarded divisions into branches, and without AVX-512's masks
//   it will not if-convert a division that might trap, so such loops stayed scalar on AVX2.
// Functions must share a loop's options to be inlined into it. Nothing enables FP traps, and
// neither option changes a value.
#pragma once

#if defined(__GNUC__) && !defined(__clang__)
#define FLUIDBED_VECTOR_OPTIONS __attribute__((optimize("no-math-errno", "no-trapping-math")))
#else
#define FLUIDBED_VECTOR_OPTIONS
#endif
