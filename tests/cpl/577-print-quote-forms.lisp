; expect: verified
;; SBCL's pretty printer (on by default) prints (quote x) as 'x and (function f) as #'f, also
;; nested and with ~s; other lists headed by those symbols print in full.
(let ((x (if (sym-bool 'b) 'a "s")))
  (assert (string= (format nil "~a" (list 'quote x)) (if (symbolp x) "'A" "'s")))
  (assert (string= (format nil "~s" (list 'quote x)) (if (symbolp x) "'A" "'\"s\"")))
  (assert (string= (format nil "~a" ''(1 2)) "'(1 2)"))
  (assert (string= (format nil "~a" (list 'a ''b (list 'function 'c))) "(A 'B #'C)"))
  (assert (string= (format nil "~a" '(quote)) "(QUOTE)"))
  (assert (string= (format nil "~a" '(quote a b)) "(QUOTE A B)"))
  (assert (string= (format nil "~s" (list 'function 'f)) "#'F"))
  (assert (string= (format nil "~a" '(function)) "(FUNCTION)")))
