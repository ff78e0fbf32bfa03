; the plan's perform calls appear in the trace; a violation after three actions
(defun perform (d) (desig-prop-value d :to))
(let ((?x (sym-int 'x 0 2)))
  (perform (an action (type walking) (to ?x)))
  (perform (an action (type turning) (to :left)))
  (assert (/= (perform (an action (type walking) (to (+ ?x 1)))) 3) () "not at 3"))
