; (zerop :a) and (mod 'a 2): type errors; a type error inside a function shows its stack
(defun halve (v) (mod v 2))
(let ((b (sym-bool 'b)))
  (halve (if b :a 4)))
