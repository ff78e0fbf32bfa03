; a local function sees the current value of a captured variable at call time
(defun f (b)
  (let ((x 1))
    (flet ((g () x))
      (when b (setq x 2))
      (g))))
(let ((b (sym-bool 'b)))
  (assert (= (f b) (if b 2 1)) () "closure sees assignment"))
