; expect: verified
(defun turn (dir)
  (case dir (left -1) (right 1) (t 0)))
(let ((b (sym-bool 'b)))
  (assert (= (turn (if b 'left 'right)) (if b -1 1)) () "case on symbols")
  (assert (= (turn 'up) 0) () "default"))
