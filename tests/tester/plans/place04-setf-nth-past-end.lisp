; setf of nth past the end of the list is an error in SBCL
(let ((l (list 1 2)) (b (sym-bool 'b)))
  (when b (setf (nth 5 l) 0))
  (assert (= (length l) 2) () "len"))
