;;; A kitchen for CRAM plans (the household case study, docs/household.md).
;;;
;;; Locations :counter, :sink, :drawer and :table; objects cup, plate, spoon, bowl (the
;;; first *objects* of them), each at a symbolic initial location; a robot with one arm that
;;; holds at most one object. `perform` takes CRAM action designators, as in Listing 2 of the
;;; paper: (an action (type navigating) (location (a location (on ?place)))), (a motion (type
;;; looking) (target (a location (on ?place)))), (an action (type detecting) (object (an
;;; object (type ?obj)))), picking-up (object …), placing (object …) (target (a location (on
;;; …)))). The environment may fail an action: perception may miss a visible object, a grasp
;;; may slip, placing may fail (the object stays in the hand) — each a sym per attempt, part
;;; of the counterexample. The model promises at most *max-failures* failures in a run (an
;;; assumption: a plan that retries that often must succeed).

(define-condition object-not-found (cpl:plan-failure)
  ((object :initarg :object :reader failed-object)))
(define-condition object-dropped (cpl:plan-failure)
  ((object :initarg :object :reader failed-object)))
(define-condition placing-failed (cpl:plan-failure)
  ((object :initarg :object :reader failed-object)))

(defparameter *objects* 3)          ; how many objects the scene has (1-4)
(defparameter *max-failures* 1)     ; failures the environment causes in a run at most
(defparameter *all-objects* '(cup plate spoon bowl))
(defparameter *places* '(:counter :sink :drawer))

(defvar *robot-at* :door)
(defvar *held* nil)
(defvar *where* nil)                ; ((object location) …)
(defvar *failures* 0)               ; failures so far

(defun first-n (n l)
  (if (or (<= n 0) (null l)) nil (cons (car l) (first-n (- n 1) (cdr l)))))

(defun scene-objects () (first-n *objects* *all-objects*))

(defun location-of (obj) (second (assoc obj *where*)))

(defun put (obj loc)
  "OBJ is now at LOC (and nowhere else)."
  (let ((rest nil))
    (dolist (e *where*)
      (unless (eq (first e) obj) (push e rest)))
    (setf *where* (cons (list obj loc) rest))))

(defun initial-location (obj)
  (case (sym-int (format nil "~a-at" obj) 0 2)
    (0 :counter)
    (1 :sink)
    (t :drawer)))

(defun setup-kitchen ()
  (setf *robot-at* :door *held* nil *where* nil *failures* 0)
  (dolist (o (scene-objects))
    (put o (initial-location o))))

(defun environment-fails (obj what)
  "Whether the environment makes this attempt on OBJ fail (a sym named after both)."
  (let ((fails (and (< *failures* *max-failures*)
                    (sym-bool (format nil "~a-~a" obj what)))))
    (when fails (incf *failures*))
    fails))

;;; The actions.

(defun navigate (place) (setf *robot-at* place))

(defun detect (obj)
  (unless (and (eq (location-of obj) *robot-at*)
               (not (environment-fails obj "missed")))
    (cpl:fail 'object-not-found :object obj))
  obj)

(defun pick-up (obj)
  (assert (null *held*) () "the arm holds one object at most")
  (assert (eq (location-of obj) *robot-at*) () "objects are picked up where they are")
  (when (environment-fails obj "slips")
    (cpl:fail 'object-dropped :object obj))
  (setf *held* obj)
  (put obj :arm))

(defun place (obj target)
  (assert (eq *held* obj) () "only the held object is placed")
  (assert (eq *robot-at* target) () "objects are placed where the robot is")
  (when (environment-fails obj "place-fails")
    (cpl:fail 'placing-failed :object obj))
  (setf *held* nil)
  (put obj target))

(defun perform (d)
  (let ((type (desig-prop-value d :type)))
    (case type
      (:navigating (navigate (desig-prop-value (desig-prop-value d :location) :on)))
      (:looking t)
      (:detecting (detect (desig-prop-value (desig-prop-value d :object) :type)))
      (:picking-up (pick-up (desig-prop-value (desig-prop-value d :object) :type)))
      (:placing (place (desig-prop-value (desig-prop-value d :object) :type)
                       (desig-prop-value (desig-prop-value d :target) :on)))
      (t (error "the kitchen cannot perform ~a" type)))))

;;; What a set table is (paper §IV-B: the goal and consistency of the model's state).

(defun consistent ()
  (assert (or (null *held*) (eq (location-of *held*) :arm)) () "the held object is in the arm")
  (dolist (o (scene-objects))
    (assert (= (count o (mapcar-first *where*)) 1) () "no object is in two places")))

(defun mapcar-first (l) (if (null l) nil (cons (first (car l)) (mapcar-first (cdr l)))))

(defun table-is-set ()
  (consistent)
  (assert (null *held*) () "the arm is empty at the end")
  (dolist (o (scene-objects))
    (assert (eq (location-of o) :table) () "every object is on the table")))
