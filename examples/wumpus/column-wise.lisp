;;;; column-wise.lisp: the Column-wise Plan (paper §IV-A2, Listing 8).
;;;; In each column the agent walks as far north as safely possible, returns to the
;;;; southernmost room of the column, and moves one column east if that room's neighbourhood
;;;; was safe; it picks up the gold where it glitters. After the last column (or when it cannot go
;;;; east) it returns to (0, 0) along the bottom row and climbs out.
;;;;
;;;; Why it is safe: it leaves a room for an unexplored one only when `is-neighborhood-safe`
;;;; held there (no breeze, and no stench or the stench vanished after its shot), so every
;;;; neighbour is free of pits and of a live Wumpus; the ways back are rooms it has visited.
(load "wumpus-world.lisp")
(load "agent.lisp")

;; Listing 8.
(defun is-neighborhood-safe ()
  (if (perform (an action (type perceive) (signal breeze)))
      nil
      (if (perform (an action (type perceive) (signal stench)))
          (if *has-arrow*
              (progn
                (perform (an action (type shooting)))
                (setq *has-arrow* nil)
                (not (perform (an action (type perceive) (signal stench)))))
              nil)
          t)))

(load "column-wise-explore.lisp")

(cpl:top-level (column-wise))
