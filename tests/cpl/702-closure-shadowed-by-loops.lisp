; expect: violated
; The loop variable of `dolist`, `dotimes` and `loop for` shadows a binding that a local
; function defined outside the loop reads; a local function defined in the loop body calls
; it, and reads the loop variable itself.
(defun loops (k)
  (let ((i k) (out nil))
    (flet ((outer () i))
      (dolist (i (list 10 20))
        (flet ((in () (list i (outer))))
          (push (in) out)))
      (dotimes (i 2)
        (flet ((in () (list i (outer))))
          (push (in) out)))
      (loop for i from 5 to 6
            do (flet ((in () (list i (outer))))
                 (push (in) out)))
      (reverse out))))
(let ((k (sym-int 'k 0 2)))
  (assert (equal (loops k)
                 (list (list 10 k) (list 20 k) (list 0 k) (list 1 k) (list 5 k) (list 6 k))))
  (assert (/= k 2) () "k is 2"))
