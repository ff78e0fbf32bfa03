; &key with defaults and supplied-p
(defun move (&key (speed 1 speed-p) (dir :left))
  (list speed speed-p dir))
(let ((s (sym-int 's 0 3)))
  (assert (equal (move) '(1 nil :left)) () "all defaults")
  (assert (equal (move :dir :right :speed s) (list s t :right)) () "any order")
  (assert (equal (move :speed 1) '(1 t :left)) () "supplied equals default"))
