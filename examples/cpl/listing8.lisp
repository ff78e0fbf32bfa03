;;; Listing 8 of the paper: is-neighborhood-safe of the column-wise Wumpus plan, against a
;;; tiny mock of the world's perception (the full model is examples/wumpus/wumpus-world.lisp).
(defvar has-arrow t)
(defvar *breeze* nil)
(defvar *stench* nil)

(defun perform (d)
  (case (desig-prop-value d :type)
    (:perceive (if (eq (desig-prop-value d :signal) :breeze) *breeze* *stench*))
    (:shooting (setq *stench* nil) t)
    (t nil)))

(defun is-neighborhood-safe ()
  (if (perform (an action (type perceive) (signal breeze)))
      nil
      (if (perform (an action (type perceive) (signal stench)))
          (if has-arrow
              (progn
                (perform (an action (type shooting)))
                (setq has-arrow nil)
                (not (perform (an action (type perceive) (signal stench)))))
              nil)
          t)))

(setq *breeze* (sym-bool 'breeze))
(setq *stench* (sym-bool 'stench))
(let ((safe (is-neighborhood-safe)))
  (assert (eq safe (not *breeze*)) () "safe exactly when there is no breeze"))
