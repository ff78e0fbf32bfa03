;; set: l='(3) mode='fast
; expect: verified
;; A --set value is a form that replaces the initial value form: it is evaluated where the
;; defparameter is, in seecer and in the SBCL prelude alike ('(3) is the list (3), not
;; (quote (3))).
(defparameter *mode* 'slow)
(defparameter *l* (list 1 2))
(assert (eq *mode* 'fast) () "mode is the symbol FAST")
(assert (equal *l* '(3)) () "l is the list the form makes")
