;;;; column-wise-faulty.lisp: the faulty Column-wise Plan (paper §IV-A2): Listing 8 without
;;;; the `not` of its line 9, so a stench that survives the shot counts as safe.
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
                (perform (an action (type perceive) (signal stench))))   ; the bug: no `not`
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
