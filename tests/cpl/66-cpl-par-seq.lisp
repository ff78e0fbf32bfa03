; expect: violated
(defparameter *log* nil)
(defun perform (d) (push (desig-prop-value d :type) *log*) t)
(cpl:def-top-level-cram-function main (n)
  (cpl:par
    (exe:perform (an action (type looking)))
    (cpl:seq
      (perform (an action (type placing)))
      (when (> n 1) (perform (an action (type waving)))))))
(main (sym-int 'n 0 2))
(assert (< (length *log*) 3) () "at most two actions")
(assert (eq (car (last-action)) :placing) () "never reached")
