; return-from an outer block through an inner one
(let ((x (sym-int 'x 0 3)))
  (assert (= (block outer
               (block inner
                 (when (= x 1) (return-from outer 100))
                 (when (= x 2) (return-from inner 200)))
               (+ x 1000))
             (cond ((= x 1) 100) (t (+ x 1000))))
          () "blocks"))
