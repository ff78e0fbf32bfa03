; flet: a local function reading an enclosing parameter
(defun scale-all (k a b)
  (flet ((sc (x) (* k x)))
    (+ (sc a) (sc b))))
(let ((k (sym-int 'k -2 2)))
  (assert (= (scale-all k 1 2) (* 3 k)) () "flet"))
