; return-from the enclosing defun from inside a local function
(defun find-it (k)
  (flet ((check (x) (when (= x k) (return-from find-it (* 10 x)))))
    (check 1) (check 2)
    :none))
(let ((k (sym-int 'k 0 3)))
  (assert (eql (find-it k) (if (<= 1 k 2) (* 10 k) :none)) () "non-local return"))
