; expect: violated
; The index of an nth place is evaluated once: a counter shows it.
(defvar *c* 0)
(let ((l (list 1 2 3))
      (ll (list nil nil nil))
      (a (sym-int 'a 0 3)))
  (case a
    (0 (incf (nth (progn (incf *c*) 0) l)))
    (1 (pop (nth (progn (incf *c*) 1) ll)))
    (2 (push 5 (nth (progn (incf *c*) 2) ll)))
    (3 (setf (nth (progn (incf *c*) 0) l) 4)))
  (assert (= *c* 1) () "index once")
  (assert (/= a 2) () "a is 2"))
