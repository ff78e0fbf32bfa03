; one-argument floor/truncate of ratios
(let ((x (sym-int 'x -5 5)))
  (assert (= (floor (/ x 2)) (if (evenp x) (/ x 2) (/ (- x 1) 2))) () "floor ratio")
  (assert (= (truncate (/ x 2)) (if (evenp x) (/ x 2) (if (> x 0) (/ (- x 1) 2) (/ (+ x 1) 2)))) () "truncate ratio"))
