;; set: limit=2
; expect: violated
(defparameter *limit* 10)
(let ((a (sym-int 'a 0 3)))
  (assert (< a *limit*) () "below limit"))
