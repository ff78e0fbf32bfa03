; expect: violated
(let* ((a (sym-int 'a 0 2)) (l (cons a (list 1 2))))
  (assert (equal (reverse l) (list 2 1 a)) () "reverse")
  (assert (= (length (append l l nil)) 6) () "append")
  (assert (not (equal (append (list a) (list a)) (list 0 0))) () "not two zeros"))
