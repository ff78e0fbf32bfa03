; expect: violated
;; Characters and strings are told apart (hunt6 003a-d: each was verified wrongly), and the
;; character functions signal SBCL's type errors.
(let ((k (sym-int 'k 0 6)) (n (sym-int 'n 0 1)))
  (case k
    (0 (assert (stringp (if (= n 0) #\a #\b))))
    (1 (assert (eql (string #\a) #\a)))
    (2 (assert (equal (list n #\a) (list n "a"))))
    (3 (assert (= 1 (case (format nil "~a" n) (#\0 1) (#\1 1) (t 2)))))
    (4 (char-code (if (= n 0) "a" 'a)))
    (5 (code-char (if (= n 0) -1 1114112)))
    (t (assert (char= (code-char (+ 97 n)) #\a)))))
