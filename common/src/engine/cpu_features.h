// What the CPU this process runs on can execute, as far as the pair kernels care (pair_kernel.h). Asked
// of the CPU once per process (GCC's and clang's __builtin_cpu_supports, which reads CPUID and the OS's
// register support); the binary itself is built for baseline x86-64.
#pragma once

namespace wetgran::engine {

struct CpuFeatures {
  bool avx2 = false;    // AVX2 with POPCNT
  bool avx512 = false;  // AVX-512 F, DQ, BW and VL with POPCNT

  static const CpuFeatures& host() {
    static const CpuFeatures features = detect();
    return features;
  }

 private:
  static CpuFeatures detect() {
    CpuFeatures f;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    const bool popcnt = __builtin_cpu_supports("popcnt");
    f.avx2 = popcnt && __builtin_cpu_supports("avx2");
    f.avx512 = popcnt && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
#endif
    return f;
  }
};

}  // namespace wetgran::engine
