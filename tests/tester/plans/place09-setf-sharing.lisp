; two variables holding the same list: Lisp shares the cons (docs: seecer does not)
; tester: divergence
(let* ((a (list 1 2)) (b a))
  (setf (car a) 9)
  (assert (= (car b) 9) () "shared cons"))
