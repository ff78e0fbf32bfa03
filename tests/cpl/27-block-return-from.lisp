; expect: verified
(let ((a (sym-int 'a 0 3)))
  (let ((r (block outer
             (let ((b (* a 2)))
               (when (> b 2) (return-from outer :big))
               :small))))
    (assert (eq r (if (> a 1) :big :small)) () "block result")))
