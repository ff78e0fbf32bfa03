; expect: verified
;; Characters outside ASCII are exact where the answer is arithmetic on codes (`char-code`,
;; `code-char`, `char=`, `char<`, `char` of a string, `~a`); `case` and `eql` on a character
;; chosen by a symbolic index of a string; SBCL's answers written out.
(let* ((k (sym-int 'k 0 4)) (s "héλ7x") (c (char s k)))
  (assert (= (char-code #\é) 233) () "char-code")
  (assert (char= (code-char 955) #\λ) () "code-char")
  (assert (char< #\z #\é #\λ) () "char< by code")
  (assert (string= (format nil "~a~c" #\é #\λ) "éλ") () "~a ~c")
  (assert (string= (string #\λ) "λ") () "string")
  (assert (= (char-code c) (case k (0 104) (1 233) (2 955) (3 55) (t 120))) () "char at a symbolic index")
  (assert (= (case c (#\h 0) (#\é 1) ((#\λ #\7) 2) (t 3)) (case k (0 0) (1 1) ((2 3) 2) (t 3))) () "case")
  (assert (eq (eql c #\λ) (= k 2)) () "eql")
  (assert (string= (string c) (case k (0 "h") (1 "é") (2 "λ") (3 "7") (t "x"))) () "string of it")
  (assert (string= (format nil "~a|~a" #\Tab #\Newline) (concatenate 'string (list #\Tab #\| #\Newline))) () "princ of controls")
  (assert (eql (digit-char-p (char "z" 0) 36) 35) () "radix 36")
  (assert (null (digit-char-p #\8 8)) () "radix 8")
  (assert (eql (char-upcase #\a) #\A) () "char-upcase")
  (assert (eql (char-downcase #\Z) #\z) () "char-downcase"))
