; min, max, abs with ratios and negatives
(let ((x (sym-int 'x -3 3)))
  (assert (= (abs (/ x 2)) (/ (abs x) 2)) () "abs ratio")
  (assert (= (max x 1/2 -7) (if (> x 0) x 1/2)) () "max")
  (assert (= (min x) x) () "min single")
  (assert (<= (min x 0) 0 (max x 0)) () "between"))
