; for x in list combined with while; the while test runs in clause order
(let ((k (sym-int 'k 0 4)) (seen 0))
  (loop for x in (list 1 2 3 4)
        while (< x k)
        do (incf seen))
  (assert (= seen (max 0 (- k 1))) () "while stops"))
