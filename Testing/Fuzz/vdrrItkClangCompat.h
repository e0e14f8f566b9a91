#ifndef vdrrItkClangCompat_h
#define vdrrItkClangCompat_h

// Force-included (-include) in clang builds (the fuzz build). Debian's ITK 5.2 generated its
// itk_compiler_detection.h for GCC only and stops with "Unsupported compiler" under clang. Its
// feature tests are plain C++11/14 checks on the compiler version, which clang 14 passes as GCC 12
// would, so the header is read once here as if by GCC 12 and its include guard keeps ITK's own
// headers from reading it again. The compiler's macros are restored afterwards.
#if defined(__clang__) && defined(__has_include)
#if __has_include(<itk_compiler_detection.h>)
#pragma push_macro("__clang__")
#pragma push_macro("__GNUC__")
#pragma push_macro("__GNUC_MINOR__")
#undef __clang__
#undef __GNUC__
#undef __GNUC_MINOR__
#define __GNUC__ 12
#define __GNUC_MINOR__ 2
#include <itk_compiler_detection.h>
#pragma pop_macro("__GNUC_MINOR__")
#pragma pop_macro("__GNUC__")
#pragma pop_macro("__clang__")
#endif
#endif

#endif
