; eql/equal of equal rationals, = across ratio and integer
(let ((x (sym-int 'x 0 4)))
  (assert (eql (/ x 2) (/ (* 2 x) 4)) () "eql ratios")
  (assert (= (/ 4 2) 2) () "2")
  (assert (equal (list (/ x 2)) (list (/ (* 3 x) 6))) () "equal ratios"))
