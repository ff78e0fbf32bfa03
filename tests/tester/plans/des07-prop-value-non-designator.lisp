; desig-prop-value of something that is not a designator
(let ((b (sym-bool 'b)))
  (when b (desig-prop-value (list :type :x) :type)))
