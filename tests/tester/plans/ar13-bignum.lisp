; big integers are exact
(let ((x (sym-int 'x 1 3)))
  (assert (= (* 1000000000000 1000000000000 x) (* x (* 1000000 1000000 1000000 1000000))) () "bignum")
  (assert (> (* 4611686018427387904 2) 4611686018427387904) () "past fixnum"))
