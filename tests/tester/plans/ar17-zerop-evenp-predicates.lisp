; evenp/oddp/zerop/plusp/minusp and numberp
(let ((x (sym-int 'x -3 3)))
  (assert (not (eq (evenp x) (oddp x))) () "even xor odd")
  (assert (eq (zerop x) (= x 0)) () "zerop")
  (assert (eq (plusp x) (> x 0)) () "plusp")
  (assert (numberp x) () "numberp")
  (assert (not (minusp (abs x))) () "abs"))
