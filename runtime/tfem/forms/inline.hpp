// The form templates are small loops over compile-time sizes, called once per residual.
// Forcing them inline into the generated members (and those into the runtime's Newton
// loop) keeps or lowers the per-step instruction count of the former in-class code for
// most schemes; where forcing measured worse (the stage form's tangent helpers, the
// eliminated form) the templates are plain `inline`. Measurements (callgrind):
// docs/bench/forms_before_after.txt.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define TFEM_FORMS_INLINE inline __attribute__((always_inline))
#else
#define TFEM_FORMS_INLINE inline
#endif
