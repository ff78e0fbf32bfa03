; expect: violated
;; The second draw of x is x#2; a sym the plan names "x#2" is another value (first drawn it is
;; x#2#1), so b = 1 and c = 2 is a world. (Both names once meant one solver variable.)
(let* ((a (sym-int 'x 0 3)) (b (sym-int 'x 0 3)) (c (sym-int "x#2" 0 3)) (d (sym-int "x#2" 0 1)))
  (declare (ignorable a))
  (assert (or (/= b 1) (/= c 2) (/= d 1)) () "b=1, c=2 and d=1 is possible"))
