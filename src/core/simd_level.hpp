#pragma once
// The SIMD instruction sets the engine's kernels are written for, and the widest this CPU runs.
// Every kernel gives the same results; tests and benchmarks choose one to compare them.

#include <cstdint>

namespace handseg::detail {

enum class SimdLevel : std::uint8_t { None, Avx2, Avx512 };

/// The widest level this CPU runs (None off x86-64 or without AVX2).
SimdLevel best_simd_level();

}  // namespace handseg::detail
