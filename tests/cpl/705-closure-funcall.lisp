; expect: violated
; `funcall` of `#'h` for local functions that capture shadowed
; bindings, from the binder, from another local function and from a nested one.
(defun fc (k)
  (let ((v k))
    (flet ((h5 (d) (+ v d)))
      (let ((v (* 10 k)))
        (flet ((h8 () (list v (funcall #'h5 1) (funcall #'h5 2))))
          (flet ((h9 (v) (list v (funcall #'h8))))
            (list (funcall #'h9 :p) (funcall #'h5 0))))))))
(let ((k (sym-int 'k 0 2)))
  (assert (equal (fc k) (list (list :p (list (* 10 k) (+ k 1) (+ k 2))) k)))
  (assert (/= k 1) () "k is 1"))
