// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The compiled mode: `HIFES_EXTERN_TEMPLATE(declaration)` after a template's definition.
///
/// hifes is header-only by default, and every translation unit that calls, say, `observe()`
/// compiles the whole inference (about 10 s at -O2). Linking the CMake target
/// `hifes::compiled` (a static library) defines `HIFES_EXTERN_TEMPLATES`: the entry points for
/// `double` listed with this macro are then declared `extern template`, so a unit that calls
/// them compiles none of the code beneath them, and the library's one unit (where
/// `HIFES_INSTANTIATE_TEMPLATES` is defined) holds their explicit instantiations. The non-template
/// functions are declared only in such a unit (detail/bodies.hpp). The headers, and so the
/// behaviour, are the same in both modes. docs/style.md lists the entry points.

#if defined(HIFES_INSTANTIATE_TEMPLATES)
/// @brief In the compiled mode's own unit: an explicit instantiation definition.
#define HIFES_EXTERN_TEMPLATE(...) template __VA_ARGS__;
#elif defined(HIFES_EXTERN_TEMPLATES)
/// @brief In a unit that links hifes::compiled: an explicit instantiation declaration.
#define HIFES_EXTERN_TEMPLATE(...) extern template __VA_ARGS__;
#else
/// @brief Header-only (the default): nothing.
#define HIFES_EXTERN_TEMPLATE(...)
#endif
