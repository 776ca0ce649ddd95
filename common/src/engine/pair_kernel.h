// The implementations of the pair loop's pair pass (PairForces::pair_pass and compute without energies):
// the scalar loop, the reference, and vector kernels for AVX2 and AVX-512 (pair_chunk.h), each for the
// Hertz and the linear law. All give bit-identical forces, sums and bridge states, so which one ran is not
// part of a run's identity; it is a fact of the machine, like the CPU. One binary for baseline x86-64
// holds all of them; a kernel runs only where the CPU has its instructions (cpu_features.h).
#pragma once

#include <string_view>

namespace wetgran::engine {

enum class PairKernel { Scalar, Avx2, Avx512 };

inline constexpr PairKernel kPairKernels[] = {PairKernel::Scalar, PairKernel::Avx2, PairKernel::Avx512};

// "scalar", "avx2", "avx512".
std::string_view pair_kernel_name(PairKernel k);
// The kernel of that name; throws std::invalid_argument naming the allowed names.
PairKernel pair_kernel_from_name(std::string_view name);
// Whether this CPU can run k.
bool pair_kernel_supported(PairKernel k);
// The fastest kernel this CPU runs: AVX-512, else AVX2, else scalar.
PairKernel best_pair_kernel();

// The kernel a PairForces gets when constructed without one: best_pair_kernel() unless set (for the
// protocol's own PairForces, which tests and benchmarks cannot reach). set_default_pair_kernel throws
// std::invalid_argument when the CPU cannot run k.
PairKernel default_pair_kernel();
void set_default_pair_kernel(PairKernel k);

}  // namespace wetgran::engine
