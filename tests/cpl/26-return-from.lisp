; expect: violated
(defun find-first (target items)
  (dolist (x items)
    (when (= x target) (return-from find-first t)))
  nil)
(let ((a (sym-int 'a 0 4)))
  (assert (find-first a (list 0 1 2 3)) () "found"))
