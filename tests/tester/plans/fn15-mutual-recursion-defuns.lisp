; mutual recursion between defuns, with an error on the odd path
(defun my-even (n) (if (= n 0) t (my-odd (- n 1))))
(defun my-odd (n) (if (= n 0) nil (my-even (- n 1))))
(let ((n (sym-int 'n 0 9)))
  (assert (my-even (* 2 n)) () "2n even")
  (assert (not (my-odd n)) () "n not odd"))
