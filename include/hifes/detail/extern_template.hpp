// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The compiled mode: `HIFES_EXTERN_TEMPLATE(declaration)` after a template's definition,
/// `HIFES_INLINE` and `HIFES_BODIES` around a non-template function's body.
///
/// hifes is header-only by default, and every translation unit that calls, say, `observe()`
/// compiles the whole inference (about 10 s at -O2). Linking the CMake target
/// `hifes::compiled` (a static library) defines `HIFES_EXTERN_TEMPLATES`: the entry points for
/// `double` listed with this macro are then declared `extern template`, so a unit that calls
/// them compiles none of the code beneath them, and the library's one unit (where
/// `HIFES_INSTANTIATE_TEMPLATES` is defined) holds their explicit instantiations. The non-template
/// functions are declared only in such a unit (HIFES_INLINE, below). The headers, and so the
/// behaviour, are the same in both modes. docs/style.md lists the entry points.
///
/// A non-template function of more than a few lines is written
///
///     HIFES_INLINE R f(args)
///     #if HIFES_BODIES
///     { ... }
///     #else
///         ;
///     #endif
///
/// Header-only (the default) it is an inline definition, as before. In a unit that links
/// `hifes::compiled` (`HIFES_EXTERN_TEMPLATES`) it is a declaration only: the unit neither parses
/// its body nor instantiates the templates the body uses, and the call links to the one
/// definition in hifes::compiled's unit (`HIFES_INSTANTIATE_TEMPLATES`), where it is an ordinary
/// (non-inline) definition. docs/style.md ("The compiled mode") gives the figures.

#if defined(HIFES_INSTANTIATE_TEMPLATES)
/// @brief In the compiled mode's own unit: an explicit instantiation definition.
#define HIFES_EXTERN_TEMPLATE(...) template __VA_ARGS__;
/// @brief Define the bodies: hifes::compiled's own unit.
#define HIFES_BODIES 1
/// @brief Not inline: the one definition, in hifes::compiled.
#define HIFES_INLINE
#elif defined(HIFES_EXTERN_TEMPLATES)
/// @brief In a unit that links hifes::compiled: an explicit instantiation declaration.
#define HIFES_EXTERN_TEMPLATE(...) extern template __VA_ARGS__;
/// @brief Declarations only: a unit that links hifes::compiled.
#define HIFES_BODIES 0
/// @brief Not inline: defined in hifes::compiled.
#define HIFES_INLINE
#else
/// @brief Header-only (the default): nothing.
#define HIFES_EXTERN_TEMPLATE(...)
/// @brief Header-only: every body in the header.
#define HIFES_BODIES 1
/// @brief Header-only: an inline definition.
#define HIFES_INLINE inline
#endif
