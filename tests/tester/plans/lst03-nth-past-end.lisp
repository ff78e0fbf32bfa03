; nth past the end is nil; car/cdr of nil are nil; second of a one-element list is nil
(let ((x (sym-int 'x 0 3)))
  (assert (null (nth 5 (list x 2))) () "past end")
  (assert (null (car nil)) () "car nil")
  (assert (null (cdr nil)) () "cdr nil")
  (assert (null (second (list x))) () "second short"))
