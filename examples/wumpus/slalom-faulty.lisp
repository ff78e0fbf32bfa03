;;;; slalom-faulty.lisp: the faulty Slalom Plan (paper §IV-A1). It explores as slalom.lisp
;;;; does, but takes an incorrect path home: it retraces its path with the directions as it
;;;; walked them, not reversed, so it walks on into rooms it has not explored.
(load "wumpus-world.lisp")
(load "agent.lisp")

(defvar *path* nil)

(defun go-home ()
  "The bug: the walked directions are replayed as they are, not turned around."
  (dolist (d (reverse *path*))
    (face d)
    (step-forward))
  (setq *path* nil)
  (climb-out))

(defun try-move (direction)
  (face direction)
  (let ((stench (sense :stench)))
    (cond ((and stench (not *has-arrow*)) :stop)
          (t
           (when stench (shoot))
           (if (step-forward)
               (progn (push direction *path*) :moved)
               :wall)))))

(defun explore ()
  (let ((column-direction 0) (done nil))
    (loop until done do
      (cond ((grab-if-glitter) (setq done t))
            ((sense :breeze) (setq done t))
            (t
             (let ((r (try-move column-direction)))
               (when (eq r :wall)
                 (setq r (try-move 1))
                 (when (eq r :moved)
                   (setq column-direction (if (= column-direction 0) 2 0)))
                 (when (eq r :wall) (setq done t)))
               (when (eq r :stop) (setq done t))))))))

(cpl:def-top-level-cram-function slalom ()
  (explore)
  (go-home))

(cpl:top-level (slalom))
