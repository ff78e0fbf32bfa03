; expect: verified
(let* ((a (sym-int 'a 0 2)) (l (list 0 0 0)))
  (setf (car l) a)
  (setf (nth 2 l) (+ a 1))
  (assert (= (first l) a) () "car set")
  (assert (= (third l) (1+ a)) () "nth set")
  (assert (= (second l) 0) () "untouched"))
