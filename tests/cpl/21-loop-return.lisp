; expect: verified
(let ((n (sym-int 'n 0 5)))
  (let ((r (loop for i from 0 to 10 do (when (= i n) (return (* i 10))))))
    (assert (= r (* n 10)) () "return from loop")))
