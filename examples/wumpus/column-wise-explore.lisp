;;;; column-wise-explore.lisp: the exploration of the Column-wise Plan, shared by
;;;; column-wise.lisp and column-wise-faulty.lisp (they differ in `is-neighborhood-safe`,
;;;; Listing 8, which each defines). Loaded after agent.lisp.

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
