;;; The steps both set-table plans share: searching the places in order, and placing an object
;;; on the table with up to *retries* retries of a failed placing.
(defparameter *retries* 2)

(defun search-at (?obj ?place)
  (perform (an action (type navigating) (location (a location (on ?place)))))
  (perform (an action (type detecting) (object (an object (type ?obj)))))
  ?place)

(defun find-object (?obj)
  (cpl:try-in-order
    (search-at ?obj :counter)
    (search-at ?obj :sink)
    (search-at ?obj :drawer)))

(defun place-on-table (?obj)
  (cpl:with-retry-counters ((tries *retries*))
    (cpl:with-failure-handling
        ((placing-failed (e) (cpl:do-retry tries (cpl:retry))))
      (perform (an action (type placing) (object (an object (type ?obj)))
                   (target (a location (on :table))))))))
