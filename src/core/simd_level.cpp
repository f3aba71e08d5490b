// The widest SIMD level this CPU runs (__builtin_cpu_supports reads what cpuid reported at
// start-up).

#include "core/simd_level.hpp"

#include "core/x86_intrinsics.hpp"

namespace handseg::detail {

#ifdef HANDSEG_X86_SIMD
SimdLevel best_simd_level() {
  if (__builtin_cpu_supports("avx512f")) return SimdLevel::Avx512;
  if (__builtin_cpu_supports("avx2")) return SimdLevel::Avx2;
  return SimdLevel::None;
}
#else
SimdLevel best_simd_level() {
  return SimdLevel::None;
}
#endif

}  // namespace handseg::detail
