; expect: violated
; loop errors as SBCL signals them
(let ((k (sym-int 'k 0 2)))
  (assert (= (loop for x in (if (= k 1) '(1 a) '(1 2)) sum x) 3))
  (assert (= (loop for x in (if (= k 2) '(3 b) '(3 4)) maximize x) 4)))
