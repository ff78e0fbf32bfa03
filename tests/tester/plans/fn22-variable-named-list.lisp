; Lisp-2: a variable named list next to the function list
(defun f (list) (car list))
(let ((x (sym-int 'x 0 2)))
  (let ((list (list x 1)))
    (assert (= (f list) x) () "variable list")
    (assert (equal (list list) (list (list x 1))) () "function list")))
