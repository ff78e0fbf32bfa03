; expect: violated
; A local function reads a binding that a `let` shadows where a second local function is
; defined, and the second calls the first (hunt3 f08a): the first must see its own binding,
; the second its own, in a defun and at top level, at one and two levels of shadowing, and
; with both bindings bound (a wrong binding passed would be a wrong value, not an error).
(defun one (k)
  (let ((v k))
    (labels ((h5 () v))
      (let ((v (+ k 10)))
        (flet ((h8 () (list (h5) v)))
          (list (h8) (h5) v))))))
(defun two (k)
  (let ((v k))
    (flet ((a () v))
      (let ((v (* 2 k)))
        (flet ((b () (list v (a))))
          (let ((v (* 3 k)))
            (flet ((c () (list v (b) (a))))
              (let ((v 100))
                (list v (c))))))))))
(defun unused-capture (b)
  ;; h6 uses only its parameter, so it captures nothing, and h9 (where b is h7's b) can call it.
  (flet ((h6 (x) x))
    (flet ((h7 (b) (flet ((h9 () (h6 b))) (h9))))
      (list (h7 5) (h6 b)))))
(let ((k (sym-int 'k 0 3)))
  (assert (equal (one k) (list (list k (+ k 10)) k (+ k 10))))
  (assert (equal (two k) (list 100 (list (* 3 k) (list (* 2 k) k) k))))
  (assert (equal (unused-capture k) (list 5 k)))
  ;; The same at top level.
  (let ((v (+ k 1)))
    (flet ((h5 () v))
      (let ((v (+ k 2)))
        (flet ((h8 () (list (h5) v)))
          (assert (equal (h8) (list (+ k 1) (+ k 2))))))))
  (assert (< (car (car (one k))) 3) () "k is 3"))
