; expect: verified
;; A plan is read in a package using cl, cpl, desig and exe: their external symbols written
;; with a prefix (one colon, or two for a known external) are the plan's own, and keyword::x
;; is :x. (Other packages' symbols, such as cpl::helper, are compile errors: tests/compile.rs.)
(defun helper (x) (list x 'cpl:par))
(let* ((k (sym-int 'k 0 1))
       (s (if (= k 0) 'keyword::zz :yy)))
  (assert (eq s (if (= k 0) :zz 'keyword:yy)) () "keyword package")
  (assert (eq 'cpl::par 'par) () "cpl external")
  (assert (eq 'cram-language:fail 'fail) () "full name")
  (assert (eq 'desig::a 'cram-designators:a) () "desig")
  (assert (eq 'exe:perform 'perform) () "exe")
  (assert (eq 'cl:car 'car) () "cl")
  (assert (eq 'common-lisp::nil nil) () "cl nil")
  (assert (eq 'seecer-user::helper 'helper) () "the plan's package")
  (assert (equal (helper k) (list k 'par)) () "data")
  (assert (string= (format nil "~s ~a" 'keyword::zz 'cpl:par) ":ZZ PAR") () "printing")
  (assert (eql (cl:car (list k)) k) () "cl operator")
  (assert (member s '(:zz :yy)) () "member"))
