;;;; slalom-faulty.lisp: the faulty Slalom Plan (paper §IV-A1). It explores as slalom.lisp
;;;; does, but takes an incorrect path home: it retraces its path with the directions as it
;;;; walked them, not reversed, so it walks on into rooms it has not explored.
(load "wumpus-world.lisp")
(load "agent.lisp")
(load "slalom-explore.lisp")

(defun go-home ()
  "The bug: the walked directions are replayed as they are, not turned around."
  (dolist (d (reverse *path*))
    (face d)
    (step-forward))
  (setq *path* nil)
  (climb-out))

(cpl:def-top-level-cram-function slalom ()
  (explore)
  (go-home))

(cpl:top-level (slalom))
