// The AVX2 pair kernel (pair_chunk.h): the one sweep driver (pair_sweep.h) on four pairs per 256-bit vector.
#include "engine/pair_chunk.h"

#if defined(__x86_64__)
#include "engine/simd_avx2.h"
#include "engine/pair_sweep.h"

namespace wetgran::engine {
void pair_sweep_avx2(const PairSweepInput& in, int c_begin, int c_end, PairSums& s) {
  pair_sweep<Avx2Isa>(in, c_begin, c_end, s);
}
}  // namespace wetgran::engine

#else  // not x86-64: never called (pair_kernel_supported is false)

namespace wetgran::engine {
void pair_sweep_avx2(const PairSweepInput&, int, int, PairSums&) { __builtin_trap(); }
}  // namespace wetgran::engine

#endif
