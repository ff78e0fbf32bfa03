; def-cram-function and def-top-level-cram-function with &key
(cpl:def-cram-function go-to (?place &key (speed 1))
  (list ?place speed))
(cpl:def-top-level-cram-function main (n)
  (go-to (if (> n 1) :hall :door) :speed n))
(let ((n (sym-int 'n 0 3)))
  (assert (equal (main n) (list (if (> n 1) :hall :door) n)) () "cram functions"))
