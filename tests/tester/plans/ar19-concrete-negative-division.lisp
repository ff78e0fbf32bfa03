; concrete floor/truncate/mod/rem with negatives
(let ((b (sym-bool 'b)))
  (assert (= (floor -7 2) -4) () "floor")
  (assert (= (truncate -7 2) -3) () "truncate")
  (assert (= (mod -7 2) 1) () "mod")
  (assert (= (rem -7 2) -1) () "rem")
  (assert (= (mod 7 -2) -1) () "mod neg divisor")
  (assert (= (floor 7 -2) -4) () "floor neg divisor"))
