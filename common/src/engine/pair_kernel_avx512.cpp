// The AVX-512 kernels (pair_chunk.h): the one sweep driver of the pair pass (pair_sweep.h) and the force sums
// (force_sums.h), eight disks or pairs per 512-bit vector.
#include "engine/pair_chunk.h"

#if defined(__x86_64__)
#include "engine/simd_avx512.h"
#include "engine/force_sums.h"
#include "engine/pair_sweep.h"

namespace wetgran::engine {
void pair_sweep_avx512(const PairSweepInput& in, int c_begin, int c_end, PairSums& s) {
  pair_sweep<Avx512Isa>(in, c_begin, c_end, s);
}
void force_sums_avx512(const ForceSumInput& in, double* fx, double* fy) { force_sums<Avx512Isa>(in, fx, fy); }
}  // namespace wetgran::engine

#else  // not x86-64: never called (pair_kernel_supported is false)

namespace wetgran::engine {
void pair_sweep_avx512(const PairSweepInput&, int, int, PairSums&) { __builtin_trap(); }
void force_sums_avx512(const ForceSumInput&, double*, double*) { __builtin_trap(); }
}  // namespace wetgran::engine

#endif
