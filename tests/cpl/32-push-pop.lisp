; expect: violated
(let ((a (sym-int 'a 0 3)) (stack nil))
  (push 1 stack)
  (push a stack)
  (assert (= (pop stack) a) () "pop gives last")
  (assert (= (length stack) 1) () "one left")
  (assert (/= (+ (pop stack) a) 4) () "sum"))
