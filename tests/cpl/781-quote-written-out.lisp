; expect: violated
; `(quote x)` and `(function f)` written out are the same forms as `'x` and `#'f` (hunt6 008):
; a type, a sequence type, a function designator, a `:test`, quoted data holding `quote`.
; Each `k` picks one; k = 9 fails.
(let ((k (sym-int 'k 0 9))
      (n (sym-int 'n 0 1)))
  (case k
    (0 (assert (typep n (quote integer))))
    (1 (assert (string= (concatenate (quote string) "a" "b") "ab")))
    (2 (assert (= (funcall (function car) (list n)) n)))
    (3 (assert (= (funcall (quote +) n 2) (+ n 2))))
    (4 (assert (member n (list 0 1) :test (function equal))))
    (5 (assert (member n (list 0 1) :test (quote eql))))
    (6 (assert (typep (quote a) (quote symbol))))
    (7 (assert (equal (quote (quote x)) (list 'quote 'x))))
    (8 (assert (= (funcall (cl:function 1+) n) (+ n 1))))
    (t (assert (equal (cl:quote (a b)) (quote (a c))) () "lists differ"))))
