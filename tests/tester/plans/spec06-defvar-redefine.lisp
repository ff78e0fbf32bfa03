; defvar twice: in Common Lisp the second defvar does NOT change the value
; (docs/cpl.md says seecer assigns each time, and the prelude shadows defvar the same way)
; tester: divergence
(defvar *v* 1)
(defvar *v* 2)
(assert (= *v* 1) () "defvar keeps the first value (CL)")
