; expect: verified
; Tags that are eq in Lisp are caught; unequal ones pass on to the next catch.
(defvar *l* (list 1 2))
(let ((a (sym-int 'a 0 3)))
  (assert (= (case a
               (0 (catch *l* (throw *l* 1)))
               (1 (catch 2 (catch 1 (throw 2 2))))
               (2 (catch 'outer (catch (list 'outer) (throw 'outer 3))))
               (t (catch nil (throw nil 4))))
             (+ a 1))
          () "caught by the identical tag"))
