; a top-level call of a function defined LATER in the file: undefined at run time
(let ((b (sym-bool 'b)))
  (when b (later 1)))
(defun later (x) x)
(assert (= (later 3) 3) () "after definition")
