; expect: violated
;; Designator property values as cram-designators gives them: keys and literal symbols become
;; keywords, `?var`s are evaluated when the designator is made and kept as they are (a symbol
;; stays that symbol), other forms are quoted with their symbols made keywords, nested
;; designators nest, a missing key is nil.
(let* ((?s 'glitter)
       (?n (sym-int 'n 0 3))
       (d (an action (type signalling) (signal ?s) (count ?n) (pose (list 1 2 (x y)))
              (note "text") (kw :left) (target (a location (near ?s))))))
  (assert (eq (desig-prop-value d :type) :signalling) () "symbol value is a keyword")
  (assert (eq (desig-prop-value d :signal) 'glitter) () "a ?var keeps its symbol")
  (assert (not (eq (desig-prop-value d :signal) :glitter)) () "not keywordized")
  (assert (equal (desig-prop-value d :pose) '(:list 1 2 (:x :y))) () "a form is quoted")
  (assert (equal (desig-prop-value d :note) "text") () "a string is literal")
  (assert (eq (desig-prop-value d :kw) :left) () "a keyword is literal")
  (assert (eq (desig-prop-value (desig-prop-value d :target) :near) 'glitter) () "nested")
  (assert (null (desig-prop-value d :missing)) () "missing key")
  (assert (< (desig-prop-value d :count) 3) () "count below 3"))
