; tester: unsupported
; tagbody and go
(let ((n (sym-int 'n 0 3)) (c 0))
  (tagbody
   top
     (when (< c n) (incf c) (go top)))
  (assert (= c n) () "tagbody"))
