; expect: verified
(def-cram-function walk-to (x &optional (speed 1))
  (* x speed))
(top-level
  (let ((a (sym-int 'a 0 3)))
    (assert (= (walk-to a) a) () "default speed")
    (assert (= (walk-to a 2) (* 2 a)) () "given speed")))
