; tester: unsupported
; a local function assigning an enclosing variable (docs: an error)
(defun f (n)
  (let ((acc 0))
    (flet ((add (x) (setq acc (+ acc x))))
      (dotimes (i n) (add i))
      acc)))
(let ((n (sym-int 'n 0 4)))
  (assert (= (f n) (/ (* n (- n 1)) 2)) () "sum"))
