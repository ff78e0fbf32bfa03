;;; expect: violated
;;; Like set-table.lisp, but a slipped grasp is "handled" by giving up on the object (the
;;; handler returns instead of retrying): the table is not set when a grasp slips.
(load "kitchen.lisp")
(load "steps.lisp")

(defun fetch (?obj)
  (cpl:with-retry-counters ((tries *retries*))
    (cpl:with-failure-handling
        ((cpl:composite-failure (e) (cpl:do-retry tries (cpl:retry)))
         (object-dropped (e) (return :gave-up)))
      (let ((?place (find-object ?obj)))
        (cpl:par
          (perform (a motion (type looking) (target (a location (on ?place)))))
          (perform (an action (type picking-up) (object (an object (type ?obj))))))
        :fetched))))

(defun set-table ()
  (dolist (o (scene-objects))
    (when (eq (fetch o) :fetched)
      (perform (an action (type navigating) (location (a location (on :table)))))
      (place-on-table o))))

(setup-kitchen)
(cpl:top-level (set-table))
(table-is-set)
