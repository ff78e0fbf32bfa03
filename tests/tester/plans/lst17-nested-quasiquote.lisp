; backquote inside nested lists, and quoted nested data
(let ((x (sym-int 'x 0 2)))
  (assert (equal `(go (to ,x) (via (,x ,(+ x 1)))) (list 'go (list 'to x) (list 'via (list x (+ x 1))))) () "nested")
  (assert (equal (second '(a (b c))) '(b c)) () "quoted"))
