; a special variable as a parameter of a local function
(defparameter *who* :nobody)
(defun who () *who*)
(defun f (x)
  (flet ((as (*who*) (who)))
    (as x)))
(let ((b (sym-bool 'b)))
  (assert (eq (f (if b :robot :human)) (if b :robot :human)) () "flet param binds special")
  (assert (eq (who) :nobody) () "restored"))
