// ELLIPSIS_VECTOR_CLONES: compile a function whose loops the compiler vectorizes twice, for AVX2
// and for the baseline x86-64 (SSE2), and pick the clone at load time from the CPU (GCC's
// function multiversioning: an ifunc resolver). The build stays portable: the baseline clone runs
// where AVX2 is missing. The two clones compute the same IEEE operations (the "avx2" target has
// no FMA, and ISO C++ mode does not contract a * b + c), so the results are the same bits: an
// AVX2 loop over doubles only does four lanes where SSE2 does two. Elsewhere (clang, sanitized
// and fuzzing builds, other architectures) it is empty.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(__SANITIZE_ADDRESS__)
#define ELLIPSIS_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ELLIPSIS_VECTOR_CLONES
#endif
