; expect: verified
(let ((a (sym-int 'a 0 2)))
  (assert (equal (cond ((member a (list 1 2))) (t :none)) (if (= a 0) :none (member a (list 1 2)))) () "test value"))
