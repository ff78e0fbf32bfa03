;;;; slalom.lisp: the Slalom Plan (paper §IV-A1).
;;;; The agent explores in a slalom, starting north: up column 0, east, down column 1, east,
;;;; up column 2, … On glitter it grabs the gold and returns to (0, 0) on the path it came, then
;;;; climbs out. On a stench it shoots its arrow in the direction it is about to walk; with no
;;;; arrow left, or on a breeze, it leaves without further exploration.
;;;;
;;;; Why it is safe: it enters a room only from a neighbour without a breeze (so the room has
;;;; no pit) and without a stench, or right after shooting into that room (so a Wumpus there
;;;; is dead); the way home is the way it came.
(load "wumpus-world.lisp")
(load "agent.lisp")
(load "slalom-explore.lisp")

(defun go-home ()
  "Back to (0, 0) on the path the agent came, then out."
  (dolist (d *path*)
    (face (mod (+ d 2) 4))
    (step-forward))
  (setq *path* nil)
  (climb-out))

(cpl:def-top-level-cram-function slalom ()
  (explore)
  (go-home))

(cpl:top-level (slalom))
