; expect: violated
; `(the (values … &optional …) form)` without `&rest` allows at most that many values (hunt7
; 005); a missing optional value is not checked (005b). k = 0…2 fail, 3…7 hold.
(let ((k (sym-int 'k 0 7))
      (n (sym-int 'n 0 3)))
  (case k
    (0 (the (values integer &optional) (floor n 2)))
    (1 (the (values integer &optional) (values n 2)))
    (2 (the (values &optional) (values n)))
    (3 (the (values &optional integer) (values)))
    (4 (the (values &optional string) (values)))
    (5 (the (values integer &optional string) (values n "a")))
    (6 (the (values integer &rest t) (values n 2 3)))
    (t (the (values integer) (values n 2))))
  (assert (<= 0 n 3)))
