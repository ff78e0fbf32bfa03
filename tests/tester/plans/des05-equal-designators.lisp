; two separately built designators with the same properties: not equal in Lisp (docs: equal by contents)
; tester: divergence
(let ((b (sym-bool 'b)))
  (assert (not (equal (a motion (type looking)) (a motion (type looking)))) () "distinct objects"))
