; expect: violated
; A built-in called with the wrong number of arguments compiles (with a warning) and
; signals a program-error only when the call runs, after its arguments.
(defvar *n* 0)
(defun bump () (incf *n*) 1)
(let ((a (sym-int 'a 0 6)))
  (case a
    (1 (max))
    (2 (car (bump) 2))
    (3 (1+))
    (4 (cons 1))
    (5 (funcall #'abs 1 2))
    (6 (mod 7)))
  (assert (= *n* 0) () "no bad call ran"))
