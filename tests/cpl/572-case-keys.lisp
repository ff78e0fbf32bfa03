; expect: verified
;; `case` keys as Lisp reads them: a clause head `nil` or `()` is the empty key list (never
;; applies), `'a` is the two keys QUOTE and A, `#'f` the keys FUNCTION and F, a literal
;; string or list key is never `eql` to the key; symbols, numbers and characters compare by
;; value (`tests/cpl/572-…`: every value of `i` against each kind of head).
(defun pick (i)
  (case i (0 'a) (1 'quote) (2 nil) (3 'function) (4 'f) (5 "ab") (6 #\a) (7 1/2) (t 'zz)))

(let* ((i (sym-int 'i 0 8))
       (v (pick i)))
  (assert (eq (case v (nil :empty) (otherwise :other)) (if (= i 2) :other :other)) () "nil head")
  (assert (eq (case v (() :empty) (otherwise :other)) :other) () "() head")
  (assert (eq (case v ((nil) :nil) (otherwise :other)) (if (= i 2) :nil :other)) () "(nil) head")
  (assert (eq (case v ('a :quoted) (otherwise :other)) (if (member i '(0 1)) :quoted :other)) () "'a head")
  (assert (eq (case v (#'f :fn) (otherwise :other)) (if (member i '(3 4)) :fn :other)) () "#'f head")
  (assert (eq (case v ("ab" :str) (#\a :chr) (otherwise :other)) (if (= i 6) :chr :other)) () "string key")
  (assert (eq (case v (((a)) :list) (1/2 :half) (t :other)) (if (= i 7) :half :other)) () "list key")
  (assert (eq (case v ((zz a) :sym) (otherwise :other)) (if (member i '(0 8)) :sym :other)) () "symbols"))
