; expect: violated
; (setf (nth i l) v) past the end and (setf (car nil) v) are type errors, as in Lisp.
(let ((a (sym-int 'a 0 4))
      (l (list 1 2))
      (e nil))
  (case a
    (0 (setf (nth 1 l) 9))
    (1 (setf (nth 2 l) 9))
    (2 (setf (car e) 1))
    (3 (setf (second e) 1))
    (4 (setf (first l) 7)))
  (assert (or (= a 4) (equal l (list 1 9))) () "nth 1 set")
  (assert (or (/= a 4) (equal l (list 7 2))) () "first set"))
