; return from inside a loop for-in, with a value
(let ((k (sym-int 'k 0 3)))
  (assert (eql (loop for x in (list 3 2 1 0) do (when (= x k) (return (- 3 x)))) k) () "index found"))
