;;;; wumpus-world.lisp: the environment model of the Wumpus World (paper §II-D, §III-B).
;;;;
;;;; Written in the language of the plans: `perform` (Algorithm 1) is ordinary code compiled
;;;; with the plan. The Wumpus, the gold and the pits are symbolic, so one verification covers
;;;; every valid world of the given size. Percepts are single Boolean formulas over the world's
;;;; symbols (pure comparisons, which seecer evaluates without branching): a plan's path
;;;; forks only where the plan itself looks at a percept.

(defparameter *world-size* 4)                       ; an n × n grid, (0, 0) south-west
(defparameter *pit-count* 1)
(defparameter *max-actions* (* 8 *world-size* *world-size*))

;;; ------------------------------------------------------------------ the world

(defvar *wumpus-x* (sym-int 'wumpus-x 0 (- *world-size* 1)))
(defvar *wumpus-y* (sym-int 'wumpus-y 0 (- *world-size* 1)))
(defvar *gold-x* (sym-int 'gold-x 0 (- *world-size* 1)))
(defvar *gold-y* (sym-int 'gold-y 0 (- *world-size* 1)))

;; The pits, as a list of (x y); pit i (1-based) is named pit-i-x, pit-i-y.
(defvar *pits* nil)
(dotimes (i *pit-count*)
  (push (list (sym-int (format nil "pit-~a-x" (+ i 1)) 0 (- *world-size* 1))
              (sym-int (format nil "pit-~a-y" (+ i 1)) 0 (- *world-size* 1)))
        *pits*))
(setq *pits* (reverse *pits*))

(defun ww-pit-at (x y)
  "Is there a pit in room (x, y)? A formula, not a branch."
  (let ((found nil))
    (dolist (p *pits*)
      (let ((px (first p)) (py (second p)))
        (setq found (or (eq found t) (and (= px x) (= py y))))))
    found))

(defun ww-pit-adjacent (x y)
  "Is there a pit in a room orthogonally adjacent to (x, y)?"
  (let ((found nil))
    (dolist (p *pits*)
      (let ((px (first p)) (py (second p)))
        (setq found (or (eq found t)
                        (and (= px (+ x 1)) (= py y))
                        (and (= px (- x 1)) (= py y))
                        (and (= px x) (= py (+ y 1)))
                        (and (= px x) (= py (- y 1)))))))
    found))

;;; Valid worlds.
(let ((rest *pits*))
  (loop while rest do
    (let* ((p (car rest)) (px (first p)) (py (second p)))
      (assume (not (and (= px 0) (= py 0))))             ; no pit at the entrance
      (dolist (q (cdr rest))                              ; pits in different rooms
        (let ((qx (first q)) (qy (second q)))
          (assume (not (and (= px qx) (= py qy)))))))
    (setq rest (cdr rest))))
(assume (not (and (= *wumpus-x* 0) (= *wumpus-y* 0))))   ; the Wumpus is not at the entrance
(assume (not (ww-pit-at *wumpus-x* *wumpus-y*)))          ; nor in a pit
(assume (not (ww-pit-at *gold-x* *gold-y*)))              ; the gold is not in a pit

;;; ------------------------------------------------------------------ the agent

(defvar *agent-x* 0)
(defvar *agent-y* 0)
(defvar *facing* 0)             ; 0 north, 1 east, 2 south, 3 west
(defvar *arrow* t)
(defvar *has-gold* nil)
(defvar *left-dungeon* nil)
(defvar *wumpus-alive* t)
(defvar *bump* nil)
(defvar *scream* nil)
(defvar *actions* 0)

;; Read-only accessors for the plans' consistency assertions.
(defun env-agent-x () *agent-x*)
(defun env-agent-y () *agent-y*)
(defun env-agent-facing () *facing*)
(defun env-has-gold () *has-gold*)
(defun env-wumpus-alive () *wumpus-alive*)
(defun env-left-dungeon () *left-dungeon*)

(defun ww-wumpus-here ()
  (and (eq *wumpus-alive* t) (= *wumpus-x* *agent-x*) (= *wumpus-y* *agent-y*)))

;;; ------------------------------------------------------------------ actions

(defun ww-turn (direction)
  (if (eq direction :right)
      (setq *facing* (mod (+ *facing* 1) 4))
      (setq *facing* (mod (+ *facing* 3) 4)))
  t)

(defun ww-walk ()
  (let ((nx *agent-x*) (ny *agent-y*))
    (case *facing*
      (0 (setq ny (+ ny 1)))
      (1 (setq nx (+ nx 1)))
      (2 (setq ny (- ny 1)))
      (3 (setq nx (- nx 1))))
    (if (or (< nx 0) (< ny 0) (>= nx *world-size*) (>= ny *world-size*))
        (progn (setq *bump* t) nil)
        (progn
          (setq *agent-x* nx *agent-y* ny)
          (assert (not (ww-pit-at *agent-x* *agent-y*)) () "the agent walked into a pit")
          (assert (not (ww-wumpus-here)) () "the agent walked into the live Wumpus")
          t))))

(defun ww-grab ()
  (let ((here (and (= *gold-x* *agent-x*) (= *gold-y* *agent-y*) (eq *has-gold* nil))))
    (setq *has-gold* (or (eq *has-gold* t) (eq here t)))
    here))

(defun ww-wumpus-ahead ()
  "Does the live Wumpus stand in a room straight ahead of the agent?"
  (let ((ax *agent-x*) (ay *agent-y*) (wx *wumpus-x*) (wy *wumpus-y*))
    (case *facing*
      (0 (and (eq *wumpus-alive* t) (= wx ax) (> wy ay)))
      (1 (and (eq *wumpus-alive* t) (= wy ay) (> wx ax)))
      (2 (and (eq *wumpus-alive* t) (= wx ax) (< wy ay)))
      (t (and (eq *wumpus-alive* t) (= wy ay) (< wx ax))))))

(defun ww-shoot ()
  (if (eq *arrow* nil)
      nil
      (let ((hit (ww-wumpus-ahead)))
        (setq *arrow* nil)
        (setq *wumpus-alive* (and (eq *wumpus-alive* t) (not (eq hit t))))
        (setq *scream* hit)
        t)))

(defun ww-climb ()
  (if (and (= *agent-x* 0) (= *agent-y* 0))
      (progn (setq *left-dungeon* t) t)
      nil))

(defun ww-perceive (signal)
  (let ((ax *agent-x*) (ay *agent-y*) (wx *wumpus-x*) (wy *wumpus-y*))
    (case signal
      (:glitter (and (= *gold-x* ax) (= *gold-y* ay) (eq *has-gold* nil)))
      (:stench (and (eq *wumpus-alive* t)
                    (or (and (= wx ax) (= wy ay))
                        (and (= wx (+ ax 1)) (= wy ay))
                        (and (= wx (- ax 1)) (= wy ay))
                        (and (= wx ax) (= wy (+ ay 1)))
                        (and (= wx ax) (= wy (- ay 1))))))
      (:breeze (ww-pit-adjacent ax ay))
      (:bump *bump*)
      (:scream *scream*)
      (t (error "unknown signal")))))

;;; The plan interface (Algorithm 1).
(defun perform (designator)
  (assert (not *left-dungeon*) () "the agent acted after it left the dungeon")
  (let ((type (desig-prop-value designator :type)))
    (unless (eq type :perceive)
      (setq *bump* nil *scream* nil)
      (setq *actions* (+ *actions* 1))
      (assert (<= *actions* *max-actions*) () "the agent performed more than *max-actions* actions (livelock)"))
    (case type
      (:turning (ww-turn (desig-prop-value designator :direction)))
      (:walking (ww-walk))
      (:grabbing (ww-grab))
      (:shooting (ww-shoot))
      (:climbing (ww-climb))
      (:perceive (ww-perceive (desig-prop-value designator :signal)))
      (t (error "unknown action type")))))
