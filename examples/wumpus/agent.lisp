;;;; agent.lisp: what every Wumpus plan here shares: the agent's belief about its own position
;;;; and facing, the movement primitives built on `perform`, and the consistency assertions
;;;; (paper §IV-B) that compare the belief with the environment after every move.

(defvar *bx* 0)                 ; believed position and facing (0 north, 1 east, 2 south, 3 west)
(defvar *by* 0)
(defvar *bf* 0)
(defvar *has-arrow* t)

(defun check-belief ()
  (assert (= *bx* (env-agent-x)) () "the agent's believed x position is wrong")
  (assert (= *by* (env-agent-y)) () "the agent's believed y position is wrong")
  (assert (= *bf* (env-agent-facing)) () "the agent's believed facing is wrong"))

(defun turn-right ()
  (perform (an action (type turning) (direction right)))
  (setq *bf* (mod (+ *bf* 1) 4))
  (check-belief))

(defun turn-left ()
  (perform (an action (type turning) (direction left)))
  (setq *bf* (mod (+ *bf* 3) 4))
  (check-belief))

(defun face (direction)
  "Turns until facing DIRECTION, the short way round."
  (loop while (/= *bf* direction)
        do (if (= (mod (+ *bf* 1) 4) direction) (turn-right) (turn-left))))

(defun step-forward ()
  "Walks one room ahead; nil if a wall is in the way."
  (let ((moved (perform (an action (type walking)))))
    (when moved
      (case *bf*
        (0 (setq *by* (+ *by* 1)))
        (1 (setq *bx* (+ *bx* 1)))
        (2 (setq *by* (- *by* 1)))
        (3 (setq *bx* (- *bx* 1)))))
    (check-belief)
    moved))

(defun sense (?signal)
  (perform (an action (type perceive) (signal ?signal))))

(defun shoot ()
  (perform (an action (type shooting)))
  (setq *has-arrow* nil))

(defun grab-if-glitter ()
  (when (sense :glitter)
    (perform (an action (type grabbing)))
    (assert (env-has-gold) () "the agent perceived glitter but could not grab the gold")
    t))

(defun climb-out ()
  (perform (an action (type climbing)))
  (assert (env-left-dungeon) () "the agent tried to climb out away from the entrance"))
