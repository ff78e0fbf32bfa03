; expect: violated
; catch compares tags with eql: the same list object is caught, a symbol, integer, string or
; list tag does not catch a throw to a different kind of tag (SBCL: uncaught, control-error).
; (Tags that may be equal but not identical are `unsupported`: tests/compile.rs.)
(defvar *tag* (list 1))
(let ((a (sym-int 'a 0 8)))
  (case a
    (0 (catch (list 1) (throw 'x 2)))
    (1 (catch "a" (throw 'a 1)))
    (2 (catch 1 (throw 2 5)))
    (3 (assert (= (catch *tag* (throw *tag* 4)) 4) () "same list object"))
    (4 (assert (= (catch 'k (throw 'k 6)) 6) () "symbol tag"))
    (5 (assert (= (catch 3 (throw 3 7)) 7) () "fixnum tag"))
    (6 (assert (= (catch 'k (catch 'j (throw 'k 8))) 8) () "outer symbol tag"))
    (7 (catch 'k (throw 'j 9)))
    (8 (catch 'x (throw (list 'x) 1)))))
