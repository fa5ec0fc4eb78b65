// dem/widest_simd.hpp — runs a hot loop compiled for the widest instruction set the CPU has.
//
// The engine's hot loops (engine.cpp) are compiled three times, for AVX-512, AVX2 and baseline
// x86-64, and run with the widest the CPU has: a contact's cost is mostly square roots and
// divisions, and the divider takes 8, 4 or 2 of them at once. Every clone does the same IEEE
// operations in the same order (no contraction into FMA: the engine is compiled with
// -ffp-contract=off), so every clone gives the same bits. The few loops written for AVX-512
// alone (the 3D cell's loads by rows, engine_3d.hpp) do too; a test runs the engine with each
// set the CPU has (limit_simd) and compares. `loop` is a lambda marked
// SWELLDEM_INLINE, inlined into (and so compiled for) each clone; so is everything it calls that
// must be part of the clone (the contact laws' interact(), contact.hpp). For the engine's
// translation unit only: the floating-point options that make the clones identical are set on it
// (CMakeLists.txt).
#pragma once

#define SWELLDEM_INLINE __attribute__((always_inline))

// Before a pair loop: no iteration writes what another reads (each compiler's words for that
// promise), so that the loop vectorises although its particles' data are gathered by index.
#if defined(__clang__)
#define SWELLDEM_NO_PAIR_OVERLAP _Pragma("clang loop vectorize(assume_safety)")
#else
#define SWELLDEM_NO_PAIR_OVERLAP _Pragma("GCC ivdep")
#endif

namespace swelldem::dem {

#if defined(__x86_64__)
template <class F>
__attribute__((target("avx512f"))) void on_avx512(const F& loop) { loop(); }
template <class F>
__attribute__((target("avx2"))) void on_avx2(const F& loop) { loop(); }
enum class Simd { baseline, avx2, avx512 };  // in order of width
inline Simd cpu_simd() {
  static const Simd level = __builtin_cpu_supports("avx512f") ? Simd::avx512
                            : __builtin_cpu_supports("avx2")  ? Simd::avx2
                                                              : Simd::baseline;
  return level;
}
// The set the hot loops run with: the CPU's widest, unless limit_simd lowered it.
inline Simd& simd_in_use() {
  static Simd level = cpu_simd();
  return level;
}
inline Simd widest_simd() { return simd_in_use(); }
// Runs the hot loops with at most `limit` (or the CPU's widest, if narrower): for tests, which
// compare the clones' bits.
inline void limit_simd(Simd limit) {
  simd_in_use() = static_cast<int>(limit) < static_cast<int>(cpu_simd()) ? limit : cpu_simd();
}
template <class F>
void with_widest_simd(const F& loop) {
  switch (widest_simd()) {
    case Simd::avx512: on_avx512(loop); break;
    case Simd::avx2: on_avx2(loop); break;
    case Simd::baseline: loop(); break;
  }
}
#else
template <class F>
void with_widest_simd(const F& loop) { loop(); }
#endif

}  // namespace swelldem::dem
