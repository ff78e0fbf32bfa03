; expect: violated
; A call uses the definition in force when it runs: before any defun of the name it is an
; undefined-function error; a later defun replaces the earlier one from where it runs, also
; for calls from inside functions defined before either.
(defun g () (h))
(let ((a (sym-int 'a 0 2)))
  (when (= a 1)
    (g)))
(defun h () 1)
(assert (= (g) 1))
(defun snapshot () (h))
(assert (= (snapshot) 1))
(defun h () 2)
(assert (= (g) 2))
(assert (= (h) 2))
(let ((b (sym-int 'b 0 1)))
  (when (= b 1)
    (assert (= (h) 1))))
