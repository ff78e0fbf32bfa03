; ~a and ~s of symbols, keywords, nil, t
(let ((b (sym-bool 'b)))
  (assert (equal (format nil "~a" (if b 'foo :bar)) (if b "FOO" "BAR")) () "~a sym/kw")
  (assert (equal (format nil "~s" (if b 'foo :bar)) (if b "FOO" ":BAR")) () "~s sym/kw")
  (assert (equal (format nil "~a ~a" b (not b)) (if b "T NIL" "NIL T")) () "~a bool"))
