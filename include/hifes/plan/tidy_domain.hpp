// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The Hi-Fes tidying domain (paper Sec. III-A) in typed STRIPS, as text and parsed. It
/// needs only the PDDL reader, so the planner can recognise it (see plan::TaskStructure).

#include <hifes/detail/extern_template.hpp>
#include <hifes/plan/pddl.hpp>

#include <cstdint>

namespace hifes {

/// @brief The robot's hands: Aero holds one object with both hands (the paper's default), or one
/// object in each hand.
enum class Hands : std::uint8_t { OneObject, TwoObjects };

/// @brief The tidying domain in typed STRIPS (`:strips :typing`), with comments.
///
/// A learned usage, and only a learned usage, enables stacking (as-mat), putting into
/// (as-storage) and carrying together (as-tray, as-container): an object can be held when it is
/// `liftable`, which loading deletes unless the carrier is a tray or a container.
HIFES_INLINE const char* tidy_domain_pddl()
#if HIFES_BODIES
{
  // Over 80 lines: it is the domain's PDDL text, one literal.
  return R"PDDL(; The Hi-Fes tidying domain (Nagahama & Yamazaki, Sec. III-A), written by hifes.
; Usages are static facts learned from a demonstration. PDDL forbids '?' in names, so the
; paper's as-mat? is as-mat here, and so on.
(define (domain hifes-tidy)
  (:requirements :strips :typing)
  (:types
    robot - object
    arm - object
    place - object
    item - object)
  (:predicates
    (robot-at ?r - robot ?p - place)
    ; an item resting directly at a place (an item on or in another has no place of its own)
    (at ?o - item ?p - place)
    ; the item stands at the place: resting there directly, or on a mat-only item that stands
    ; there (a loaded mat-only item cannot be lifted, so the stack below stays where it is)
    (stands ?o - item ?p - place)
    (on ?o - item ?u - item)
    (in ?o - item ?u - item)
    ; nothing rests on the item
    (clear ?o - item)
    ; the item may be picked up: nothing on or in it, or it is a tray or a container
    (liftable ?o - item)
    (free ?a - arm)
    (holding ?a - arm ?o - item)
    ; learned usages (static)
    (as-mat ?o - item)
    (as-storage ?o - item)
    (as-tray ?o - item)
    (as-container ?o - item)
    ; as-mat without as-tray, as-storage without as-container (static, written by hifes)
    (mat-only ?o - item)
    (storage-only ?o - item))

  (:action hold
    :parameters (?r - robot ?o - item ?a - arm ?p - place)
    :precondition (and (robot-at ?r ?p) (at ?o ?p) (liftable ?o) (free ?a))
    :effect (and (holding ?a ?o) (not (at ?o ?p)) (not (stands ?o ?p)) (not (free ?a))))

  (:action move
    :parameters (?r - robot ?from - place ?to - place)
    :precondition (and (robot-at ?r ?from))
    :effect (and (robot-at ?r ?to) (not (robot-at ?r ?from))))

  (:action place
    :parameters (?r - robot ?o - item ?a - arm ?p - place)
    :precondition (and (robot-at ?r ?p) (holding ?a ?o))
    :effect (and (at ?o ?p) (stands ?o ?p) (free ?a) (not (holding ?a ?o))))

  ; stacking on a learned tray: it stays liftable, and carries the load along
  (:action place-on-obj
    :parameters (?r - robot ?o - item ?a - arm ?u - item ?p - place)
    :precondition (and (robot-at ?r ?p) (holding ?a ?o) (at ?u ?p) (clear ?u) (as-mat ?u) (as-tray ?u))
    :effect (and (on ?o ?u) (free ?a) (not (holding ?a ?o)) (not (clear ?u))))

  ; stacking on a learned mat that is no tray: it can no longer be lifted, and what is put on it
  ; stands where it stands (so mats are stacked from the bottom up)
  (:action place-on-mat
    :parameters (?r - robot ?o - item ?a - arm ?u - item ?p - place)
    :precondition (and (robot-at ?r ?p) (holding ?a ?o) (stands ?u ?p) (clear ?u) (mat-only ?u))
    :effect (and (on ?o ?u) (stands ?o ?p) (free ?a) (not (holding ?a ?o)) (not (clear ?u))
                 (not (liftable ?u))))

  ; putting into a learned container: it stays liftable, and carries its content along
  (:action put-into-obj
    :parameters (?r - robot ?o - item ?a - arm ?u - item ?p - place)
    :precondition (and (robot-at ?r ?p) (holding ?a ?o) (at ?u ?p) (as-storage ?u) (as-container ?u))
    :effect (and (in ?o ?u) (free ?a) (not (holding ?a ?o))))

  ; putting into a learned storage that is no container: it can no longer be lifted
  (:action put-into-storage
    :parameters (?r - robot ?o - item ?a - arm ?u - item ?p - place)
    :precondition (and (robot-at ?r ?p) (holding ?a ?o) (at ?u ?p) (storage-only ?u))
    :effect (and (in ?o ?u) (free ?a) (not (holding ?a ?o)) (not (liftable ?u))))

  (:action take-from-obj
    :parameters (?r - robot ?o - item ?a - arm ?u - item ?p - place)
    :precondition (and (robot-at ?r ?p) (stands ?u ?p) (on ?o ?u) (liftable ?o) (free ?a))
    :effect (and (holding ?a ?o) (clear ?u) (liftable ?u) (not (on ?o ?u)) (not (stands ?o ?p))
                 (not (free ?a))))

  (:action take-out-of-obj
    :parameters (?r - robot ?o - item ?a - arm ?u - item ?p - place)
    :precondition (and (robot-at ?r ?p) (at ?u ?p) (in ?o ?u) (liftable ?o) (free ?a))
    :effect (and (holding ?a ?o) (not (in ?o ?u)) (not (free ?a))))
)
)PDDL";
}
#else
    ;
#endif

/// @brief The tidying domain, parsed.
[[nodiscard]] inline pddl::Domain tidy_domain() {
  return pddl::parse_domain(tidy_domain_pddl(), "hifes-tidy");
}

}  // namespace hifes
