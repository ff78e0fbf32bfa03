; (block nil (return v)), return-from with no value gives nil
(defun f (b) (when b (return-from f)) :done)
(let ((b (sym-bool 'b)))
  (assert (eql (block nil (when b (return 1)) 2) (if b 1 2)) () "block nil")
  (assert (eq (f b) (if b nil :done)) () "no value"))
