;;; Definitions, variables, arithmetic. Expect: violated (x = 3 makes the sum 12).
;; expect: violated
(defparameter *scale* 2)                ; a global, replaceable with --set scale=N
(defconstant +offset+ 6)

(defun scaled (x) (* x *scale*))

(let* ((x (sym-int 'x 0 3))             ; a symbolic input, 0 ≤ x ≤ 3
       (y (+ (scaled x) +offset+)))
  (assert (< y 12) () "the sum stays below 12")
  (assert (= (mod y 2) 0) () "the sum is even"))
