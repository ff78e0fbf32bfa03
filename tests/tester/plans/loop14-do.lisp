; tester: unsupported
; do loop
(let ((n (sym-int 'n 0 4)))
  (assert (= (do ((i 0 (1+ i)) (s 0 (+ s i))) ((= i n) s)) (/ (* n (- n 1)) 2)) () "do"))
