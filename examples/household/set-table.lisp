;;; Sets the table: brings every object of the kitchen to the table. Safe: it searches the
;;; places in order (try-in-order), looks while reaching (par, as Listing 2), and retries a
;;; missed detection or a slipped grasp (the whole fetch) and a failed placing, each up to
;;; *retries* times; the kitchen fails at most *max-failures* times per object.
(load "kitchen.lisp")
(load "steps.lisp")

(defun fetch (?obj)
  (cpl:with-retry-counters ((tries *retries*))
    (cpl:with-failure-handling
        (((or cpl:composite-failure object-dropped) (e) (cpl:do-retry tries (cpl:retry))))
      (let ((?place (find-object ?obj)))
        (cpl:par
          (perform (a motion (type looking) (target (a location (on ?place)))))
          (perform (an action (type picking-up) (object (an object (type ?obj))))))))))

(defun set-table ()
  (dolist (o (scene-objects))
    (fetch o)
    (perform (an action (type navigating) (location (a location (on :table)))))
    (place-on-table o)))

(setup-kitchen)
(cpl:top-level (set-table))
(table-is-set)
