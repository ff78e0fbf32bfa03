; equal between a string and a symbol, a keyword and a symbol, nil and a list
(let ((b (sym-bool 'b)))
  (assert (not (equal "a" 'a)) () "string vs symbol")
  (assert (not (eq :a 'a)) () "keyword vs symbol")
  (assert (not (equal nil (list b))) () "nil vs list"))
