#include "engine/pair_kernel.h"

#include <atomic>
#include <stdexcept>
#include <string>

#include "engine/cpu_features.h"

namespace wetgran::engine {

namespace {

// -1: not set, best_pair_kernel().
std::atomic<int> g_default{-1};

}  // namespace

std::string_view pair_kernel_name(PairKernel k) {
  switch (k) {
    case PairKernel::Scalar: return "scalar";
    case PairKernel::Avx2: return "avx2";
    case PairKernel::Avx512: return "avx512";
  }
  return "unknown";
}

PairKernel pair_kernel_from_name(std::string_view name) {
  std::string allowed;
  for (PairKernel k : kPairKernels) {
    if (pair_kernel_name(k) == name) return k;
    allowed += (allowed.empty() ? "" : ", ") + std::string(pair_kernel_name(k));
  }
  throw std::invalid_argument("pair kernel '" + std::string(name) + "': not one of " + allowed);
}

bool pair_kernel_supported(PairKernel k) {
  switch (k) {
    case PairKernel::Scalar: return true;
    case PairKernel::Avx2: return CpuFeatures::host().avx2;
    case PairKernel::Avx512: return CpuFeatures::host().avx512;
  }
  return false;
}

PairKernel best_pair_kernel() {
  if (pair_kernel_supported(PairKernel::Avx512)) return PairKernel::Avx512;
  if (pair_kernel_supported(PairKernel::Avx2)) return PairKernel::Avx2;
  return PairKernel::Scalar;
}

PairKernel default_pair_kernel() {
  const int k = g_default.load(std::memory_order_relaxed);
  return k < 0 ? best_pair_kernel() : static_cast<PairKernel>(k);
}

void set_default_pair_kernel(PairKernel k) {
  if (!pair_kernel_supported(k))
    throw std::invalid_argument("pair kernel '" + std::string(pair_kernel_name(k)) + "': this CPU cannot run it");
  g_default.store(static_cast<int>(k), std::memory_order_relaxed);
}

}  // namespace wetgran::engine
