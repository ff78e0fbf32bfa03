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

(defun pick-up ()
  "Grabbing succeeds exactly where there is glitter, so grabbing in every room picks up the
gold on glitter without a branch on the percept (one path instead of one per gold room)."
  (perform (an action (type grabbing))))

(defun explore-column ()
  "From the bottom of a column, facing north: up while safe, then back down. Returns whether
the bottom room's neighbourhood is safe."
  (pick-up)
  (let* ((bottom-safe (is-neighborhood-safe))
         (safe bottom-safe)
         (steps 0))
    (loop while safe do
      (if (step-forward)
          (progn
            (incf steps)
            (pick-up)
            (setq safe (is-neighborhood-safe)))
          (setq safe nil)))
    (face 2)
    (dotimes (i steps) (step-forward))
    bottom-safe))

(cpl:def-top-level-cram-function column-wise ()
  (let ((columns 0) (done nil))
    (loop until done do
      (face 0)
      (if (explore-column)
          (progn
            (face 1)
            (if (step-forward) (incf columns) (setq done t)))
          (setq done t)))
    (face 3)
    (dotimes (i columns) (step-forward))
    (climb-out)))

(cpl:top-level (column-wise))
