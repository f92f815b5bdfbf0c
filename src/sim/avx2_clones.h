#pragma once
// VDOCK_AVX2_CLONES before a function: GCC compiles it twice, for AVX2 and for the base
// x86-64, and picks one at load time by the CPU (target_clones). Off under ASan (the
// sanitizer build runs the plain versions) and off the x86-64 target. A cloned
// function must not take or return GCC vector types by value (the clones' ABIs differ).
#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define VDOCK_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VDOCK_AVX2_CLONES
#endif
