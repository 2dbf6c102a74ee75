#pragma once

// Shared math is compiled by the host compiler for the CPU backend and by nvcc for the CUDA
// backend. PENUMBRA_HD marks what both use, so that the two backends run the same arithmetic.
#if defined(__CUDACC__)
#define PENUMBRA_HD __host__ __device__
#define PENUMBRA_FORCEINLINE __forceinline__
#elif defined(__GNUC__)
#define PENUMBRA_HD
#define PENUMBRA_FORCEINLINE inline __attribute__((always_inline))
#else
#define PENUMBRA_HD
#define PENUMBRA_FORCEINLINE inline
#endif
