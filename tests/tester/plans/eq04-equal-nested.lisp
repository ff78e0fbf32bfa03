; equal on nested lists, nil vs (), strings inside lists
(let ((x (sym-int 'x 0 2)))
  (assert (equal nil '()) () "nil is ()")
  (assert (equal (list (list x "a") :k) (list (list x "a") :k)) () "nested")
  (assert (not (equal (list x) (list x nil))) () "length differs"))
