// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The compiled mode's declarations-only headers: `HIFES_INLINE` and `HIFES_BODIES`.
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
/// @brief Define the bodies: hifes::compiled's own unit.
#define HIFES_BODIES 1
/// @brief Not inline: the one definition, in hifes::compiled.
#define HIFES_INLINE
#elif defined(HIFES_EXTERN_TEMPLATES)
/// @brief Declarations only: a unit that links hifes::compiled.
#define HIFES_BODIES 0
/// @brief Not inline: defined in hifes::compiled.
#define HIFES_INLINE
#else
/// @brief Header-only (the default): every body in the header.
#define HIFES_BODIES 1
/// @brief Header-only: an inline definition.
#define HIFES_INLINE inline
#endif
