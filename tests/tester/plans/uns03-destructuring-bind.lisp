; tester: unsupported
; destructuring-bind
(let ((x (sym-int 'x 0 2)))
  (destructuring-bind (a b) (list x 1)
    (assert (= (+ a b) (+ x 1)) () "destructure")))
