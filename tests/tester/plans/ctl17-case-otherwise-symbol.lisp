; case on symbols and keywords (eql), ecase on keywords
(defun turn (dir) (ecase dir (:left -1) (:right 1)))
(let ((b (sym-bool 'b)))
  (assert (= (turn (if b :left :right)) (if b -1 1)) () "turn")
  (assert (eq (case 'north (north :n) (south :s)) :n) () "symbol key"))
