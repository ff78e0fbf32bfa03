; expect: violated
; Local functions across shadowing inside plans: a `par` branch calling a local function that
; reads a binding the branch's scope shadows; a local function defined in a branch calling
; one defined outside; branches assigning a cell through an outer local function; `pursue`.
(defvar *log* nil)
(cpl:def-top-level-cram-function plan (k)
  (let ((v k) (hits 0))
    (flet ((h5 () v)
           (hit () (incf hits)))
      (let ((v (+ k 10)) (a nil) (b nil))
        (cpl:par
          (setf a (list v (h5)))
          (let ((v :inner))
            (flet ((h8 () (hit) (list v (h5))))
              (setf b (h8)))))
        (assert (equal a (list (+ k 10) k)))
        (assert (equal b (list :inner k)))
        (let ((w nil))
          (cpl:pursue (setf w (list (h5) v)) (h5))
          (assert (or (null w) (equal w (list k (+ k 10))))))
        (assert (= hits 1))
        (list (h5) v hits)))))
(let ((k (sym-int 'k 0 2)))
  (assert (equal (plan k) (list k (+ k 10) 1)))
  (assert (/= k 2) () "k is 2")
  (cpl:top-level
    (let ((v k))
      (flet ((h () v))
        (let ((v :shadow))
          (cpl:par
            (push (list v (h)) *log*)
            (flet ((g () (h))) (push (g) *log*))))))
    (assert (or (equal *log* (list k (list :shadow k))) (equal *log* (list (list :shadow k) k))))))
