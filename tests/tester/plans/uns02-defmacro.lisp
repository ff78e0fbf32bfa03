; tester: unsupported
; defmacro
(defmacro twice (f) `(progn ,f ,f))
(let ((c 0))
  (twice (incf c))
  (assert (= c 2) () "macro"))
