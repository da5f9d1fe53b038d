#pragma once
//! @file config.hpp
//! Build requirements of the whole library, checked wherever any header is included.
//!
//! The floating-point contract is part of what a plan means: the same inputs and seed give the
//! same plan on the ground and in flight only if every compiler evaluates the same operations
//! in the same order. `-ffast-math` reorders and contracts freely and changes every plan, so it
//! is refused here. FMA contraction (`-ffp-contract=fast`, GCC's default with `-march=native`)
//! changes outcomes too; the exported CMake target adds `-ffp-contract=off`, and code built
//! another way should do the same (CI compares plan hashes with and without -march=native).

#if defined(__FAST_MATH__)
#error "sbmpo: -ffast-math changes the floating-point results plans depend on; build without it (see sbmpo/config.hpp)"
#endif
