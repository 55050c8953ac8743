(define (domain d) (:requirements :strips :typing) (:types thing)
 (:predicates (p ?x - thing) (q))
 (:action a :parameters (?x - thing) :precondition (p ?x) :effect (and (q) (not (p ?x)))))
----
(define (problem x) (:domain d) (:objects o - thing) (:init (p o)) (:goal (q)))
