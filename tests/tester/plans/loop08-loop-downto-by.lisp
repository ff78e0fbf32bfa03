; loop for ... downto ... by, with a do body
(let ((n (sym-int 'n 0 6)) (c 0))
  (loop for i from n downto 0 by 2 do (incf c))
  (assert (= c (+ (floor n 2) 1)) () "downto by 2"))
