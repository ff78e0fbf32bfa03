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

(defvar *path* nil)            ; directions walked so far, the latest first

(defun go-home ()
  "Back to (0, 0) on the path the agent came, then out."
  (dolist (d *path*)
    (face (mod (+ d 2) 4))
    (step-forward))
  (setq *path* nil)
  (climb-out))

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

(cpl:def-top-level-cram-function slalom ()
  (explore)
  (go-home))

(cpl:top-level (slalom))
