; expect: violated
;; Designator property values as cram-designators' parse-key-value-pairs makes them: keys and
;; literal symbols become keywords, `?var`s are evaluated when the designator is made and kept
;; as they are (a symbol stays that symbol), any other list is not evaluated but parsed
;; element by element at any depth (`(list 1 2)` holds `(:list 1 2)`, a `?var` inside is
;; evaluated, `'x` is `(:quote :x)`, t/nil/() stay), nested designators nest at any depth,
;; a missing key is nil.
(let* ((?s 'glitter)
       (?n (sym-int 'n 0 3))
       (d (an action (type signalling) (signal ?s) (count ?n) (pose (list 1 2 (x y)))
              (note "text") (kw :left) (target (a location (near ?s)))
              (mixed (list ?n t nil () 'q (a thing (name ?s)))))))
  (assert (eq (desig-prop-value d :type) :signalling) () "symbol value is a keyword")
  (assert (eq (desig-prop-value d :signal) 'glitter) () "a ?var keeps its symbol")
  (assert (not (eq (desig-prop-value d :signal) :glitter)) () "not keywordized")
  (assert (equal (desig-prop-value d :pose) '(:list 1 2 (:x :y))) () "a form is quoted")
  (assert (equal (desig-prop-value d :note) "text") () "a string is literal")
  (assert (eq (desig-prop-value d :kw) :left) () "a keyword is literal")
  (assert (eq (desig-prop-value (desig-prop-value d :target) :near) 'glitter) () "nested")
  (let ((m (desig-prop-value d :mixed)))
    (assert (equal (list (nth 0 m) (nth 1 m) (nth 2 m) (nth 3 m) (nth 4 m) (nth 5 m)) (list :list ?n t nil nil '(:quote :q))) () "mixed list")
    (assert (eq (desig-prop-value (nth 6 m) :name) 'glitter) () "designator inside a list"))
  (assert (null (desig-prop-value d :missing)) () "missing key")
  (assert (< (desig-prop-value d :count) 3) () "count below 3"))
