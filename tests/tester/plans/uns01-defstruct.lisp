; tester: unsupported
; defstruct
(defstruct robot (x 0) (y 0))
(let ((r (make-robot :x (sym-int 'x 0 2))))
  (assert (<= (robot-x r) 2) () "struct"))
