; expect: violated
; A local function reads an outer binding; a second one, whose parameter (required,
; `&optional` with and without a default and supplied-p, `&key`, `&rest`, `&aux`) has the
; same name, calls the first: the first sees the outer binding, the second its parameter.
; Also a defun parameter shadowed by a `let` (hunt3 f08b) and a default form calling the
; first function.
(defun req (v)
  (flet ((h5 () v))
    (let ((v (+ v 2)))
      (flet ((h8 () (list v (h5))))
        (h8)))))
(defun params (k)
  (let ((v k))
    (flet ((h () v))
      (flet ((r (v) (list v (h)))
             (o (&optional (v (+ 100 (h)) vp)) (list v vp (h)))
             (ky (&key (v (h)) (w 7)) (list v w (h)))
             (rs (&rest v) (list v (h)))
             (ax (&aux (v (* 2 (h)))) (list v (h))))
        (list (r 1) (o) (o 2) (ky) (ky :v 3) (rs 4 5) (ax))))))
(let ((k (sym-int 'k 0 3)))
  (assert (equal (req k) (list (+ k 2) k)))
  (assert (equal (params k)
                 (list (list 1 k)
                       (list (+ 100 k) nil k)
                       (list 2 t k)
                       (list k 7 k)
                       (list 3 7 k)
                       (list (list 4 5) k)
                       (list (* 2 k) k))))
  (assert (not (equal (req k) (list 5 3))) () "k is 3"))
