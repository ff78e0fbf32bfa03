; expect: verified
;; eq/eql compare symbols, numbers and t/nil by value; lists or strings with different
;; contents are never eql, the same list object (a variable copied) is; `member` tests with
;; eql by default and with equal on request; `equal` is structural.
(let* ((k (sym-int 'k 0 3))
       (l (list 1 2))
       (m l)
       (s (if (= k 0) 'a 'b)))
  (assert (eq s (if (= k 0) 'a 'b)) () "symbols")
  (assert (eql k k) () "numbers")
  (assert (eq m l) () "the same list")
  (assert (not (eql l (list 3))) () "different contents")
  (assert (not (eql "ab" "cd")) () "different strings")
  (assert (not (eql l 'a)) () "list and symbol")
  (assert (equal l (list 1 2)) () "equal is structural")
  (assert (equal (member k '(1 2 3)) (case k (1 (list 1 2 3)) (2 (list 2 3)) (3 (list 3)))) () "member")
  (assert (member (list 1 2) (list l (list 3)) :test #'equal) () "member :test equal")
  (assert (not (member 'z '(a b))) () "member fails"))
