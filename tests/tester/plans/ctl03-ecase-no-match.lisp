; ecase without a match is a type-error
(let ((n (sym-int 'n 0 3)))
  (ecase n
    (0 :zero)
    ((1 2) :small)))
