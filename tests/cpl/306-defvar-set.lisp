;; set: lim=1
; expect: violated
; --set gives the defvar its value; a second defvar does not change it.
(defvar *lim* 10)
(defvar *lim* 20)
(let ((a (sym-int 'a 0 3)))
  (assert (< a *lim*) () "below limit"))
