; redefining a defun: calls use the definition current at call time
(defun f () 1)
(defun g () (f))
(assert (= (g) 1) () "first definition")
(defun f () 2)
(assert (= (g) 2) () "redefinition seen by earlier caller")
(assert (= (f) 2) () "direct")
