; recursion 3000 deep with a concrete argument
(defun count-down (n acc) (if (= n 0) acc (count-down (- n 1) (+ acc 1))))
(let ((b (sym-bool 'b)))
  (assert (= (count-down 3000 (if b 1 0)) (if b 3001 3000)) () "deep"))
