; expect: verified
(let ((a (sym-int 'a -3 3)))
  (assert (eq (evenp a) (not (oddp a))) () "even odd")
  (assert (eq (zerop a) (= a 0)) () "zerop")
  (assert (eq (plusp a) (> a 0)) () "plusp")
  (assert (eq (minusp a) (< a 0)) () "minusp"))
