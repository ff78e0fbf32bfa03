; member uses eql: a list is not found in a list of lists; numbers and keywords are
(let ((x (sym-int 'x 0 3)))
  (assert (member x (list 0 1 2 3)) () "number found")
  (assert (equal (member :b '(:a :b :c)) '(:b :c)) () "tail returned")
  (assert (null (member (list 1) (list (list 1)))) () "list not eql"))
