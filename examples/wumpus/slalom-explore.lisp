;;;; slalom-explore.lisp: the exploration of the Slalom Plan, shared by slalom.lisp and
;;;; slalom-faulty.lisp (they differ in the way home). Loaded after agent.lisp.

(defvar *path* nil)            ; directions walked so far, the latest first

(defun try-move (direction)
  "Walks one room in DIRECTION if that is safe: :moved, :wall, or :stop (not safe)."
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
                 ;; The end of a column: one room east, then back the other way.
                 (setq r (try-move 1))
                 (when (eq r :moved)
                   (setq column-direction (if (= column-direction 0) 2 0)))
                 (when (eq r :wall) (setq done t)))
               (when (eq r :stop) (setq done t))))))))
