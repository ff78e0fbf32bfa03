; member returns the tail of the list; rest
(let ((x (sym-int 'x 0 3)))
  (assert (equal (member x (list 3 2 1 0))
                 (cond ((= x 3) '(3 2 1 0)) ((= x 2) '(2 1 0)) ((= x 1) '(1 0)) (t '(0))))
          () "member tail")
  (assert (equal (rest (member 1 (list 0 1 x))) (list x)) () "rest of tail"))
