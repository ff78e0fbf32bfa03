; ~a and ~s of lists with symbols, numbers, strings, nested lists
(let ((x (sym-int 'x 0 1)))
  (assert (equal (format nil "~a" (list x 'a "s" (list :k))) (if (= x 0) "(0 A s (K))" "(1 A s (K))")) () "~a list")
  (assert (equal (format nil "~s" (list x 'a "s" (list :k))) (if (= x 0) "(0 A \"s\" (:K))" "(1 A \"s\" (:K))")) () "~s list")
  (assert (equal (format nil "~a" nil) "NIL") () "~a nil"))
