// The form templates are small loops over compile-time sizes called once per residual;
// inlining them into the generated members (and those into the runtime's Newton loop)
// keeps the per-step cost of the former in-class code (measured with callgrind:
// docs/bench/forms_before_after.txt).
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define TFEM_FORMS_INLINE inline __attribute__((always_inline))
#else
#define TFEM_FORMS_INLINE inline
#endif
