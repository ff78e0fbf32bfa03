; mod and floor of ratios with two arguments
(let ((x (sym-int 'x 1 3)))
  (assert (= (mod (/ 7 2) 1) 1/2) () "mod ratio")
  (assert (= (floor (/ 7 x) 1) (floor 7 x)) () "floor ratio 1"))
