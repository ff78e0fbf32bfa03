;;;; seecer-prelude.lisp: concrete meanings for seecer's annotations and the CPL subset, so
;;;; that SBCL can run the same plan seecer verifies (the differential tests' oracle).
;;;;
;;;;   sbcl --script lisp/seecer-prelude.lisp enumerate PLAN.lisp [NAME=VALUE ...]
;;;;       runs PLAN once for every assignment of its syms (an odometer over the choices the
;;;;       run makes: sym-int draws from [LOW, HIGH], or [-6, 6] without bounds; sym-bool from
;;;;       nil, t; sym-real from -2 -1 -1/2 0 1/2 1 2 inside its bounds, plus the bounds, their
;;;;       midpoint and quarter points) and prints one line per run.
;;;;   sbcl --script lisp/seecer-prelude.lisp replay PLAN.lisp [NAME=VALUE ...] < CEXS
;;;;       runs PLAN once per line of CEXS (`name=value name=value …`, the sym values) and
;;;;       prints one line per run.
;;;;   sbcl --script lisp/seecer-prelude.lisp brute PLAN.lisp [NAME=VALUE ...]
;;;;       the brute-force baseline of `seecer table --baseline sbcl`: like enumerate, but the
;;;;       plan (with the files it loads at top level) is read and compiled once, each run
;;;;       calls the compiled code, and one summary line is printed at the end:
;;;;       `RUNS n OK a PRUNED b VIOLATIONS c MS t` (t: the runs' time in milliseconds).
;;;; NAME=VALUE arguments are --set overrides of *NAME*.
;;;;
;;;; A run's line is `OK`, `PRUNED` (an assume failed) or `VIOLATION<TAB>kind<TAB>message`
;;;; for the first violation: kind is assert, error, division-by-zero, type-error,
;;;; undefined-variable, unknown-function, arity or unhandled-failure, as in seecer's JSON.

(defpackage :seecer-prelude
  (:use :cl)
  (:export #:main))

(defpackage :cram-language
  (:nicknames :cpl)
  (:use :cl)
  (:export #:par #:seq #:top-level #:def-cram-function #:def-top-level-cram-function
           #:plan-failure #:simple-plan-failure #:composite-failure #:composite-failures
           #:fail #:with-failure-handling #:retry #:with-retry-counters #:do-retry
           #:get-counter #:reset-counter #:try-in-order #:pursue #:try-all))

(defpackage :cram-designators
  (:nicknames :desig)
  (:use :cl)
  (:export #:a #:an #:desig-prop-value))

(defpackage :cram-executive
  (:nicknames :exe)
  (:use :cl)
  (:export #:perform))

(defpackage :seecer-user
  (:use :cl :cpl :desig :exe)
  (:shadow #:assert #:load #:defvar #:defparameter #:format #:define-condition))

(pushnew :seecer *features*)

(in-package :seecer-prelude)

;;; ---------------------------------------------------------------- violations and pruning

;; A violation is thrown, not signalled: a plan's own handlers (`with-failure-handling` with
;; an `error` or `condition` clause) must not catch it.
(defun violate (kind message)
  (throw 'violation (values kind message)))

(defun prune ()
  (throw 'prune :pruned))

;;; ---------------------------------------------------------------- choices

(defvar *mode* :enumerate)
(defvar *trail* (make-array 0 :adjustable t :fill-pointer t))
(defvar *pos* 0)
(defvar *given* nil)          ; replay: alist name → value
(defvar *counts* nil)         ; names drawn in this run → count
(defvar *dir* nil)            ; the directory `load` resolves against

(defun choose (domain)
  "The next choice of this run: a value from the list DOMAIN."
  (if (< *pos* (length *trail*))
      (let ((c (aref *trail* *pos*)))
        (incf *pos*)
        (nth (first c) (second c)))
      (progn
        (vector-push-extend (list 0 domain) *trail*)
        (incf *pos*)
        (first domain))))

(defun advance ()
  "Moves the odometer to the next assignment; nil when all are done."
  (loop while (plusp (length *trail*))
        do (let ((c (aref *trail* (1- (length *trail*)))))
             (if (< (1+ (first c)) (length (second c)))
                 (progn (incf (first c)) (return-from advance t))
                 (vector-pop *trail*))))
  nil)

(defun sym-key (name)
  (let* ((base (string-downcase (if (symbolp name) (symbol-name name) (string name))))
         (n (incf (getf *counts* (intern base :keyword) 0))))
    ;; As the engine's `sym_key`: a name with a # in it is always suffixed, so that no draw of
    ;; one name is taken for a draw of another.
    (if (and (= n 1) (not (find #\# base))) base (cl:format nil "~a#~a" base n))))

(defun draw (name domain default)
  (let ((key (sym-key name)))
    (if (eq *mode* :replay)
        (let ((v (assoc key *given* :test #'string=)))
          (if v (cdr v) default))
        (choose domain))))

(defun range (lo hi)
  (loop for i from lo to hi collect i))

(in-package :seecer-user)

(defun sym-int (name &optional low high)
  (let ((v (seecer-prelude::draw name (seecer-prelude::range (or low -6) (or high 6)) 0)))
    (when (and low (< v low)) (seecer-prelude::prune))
    (when (and high (> v high)) (seecer-prelude::prune))
    v))

(defun sym-bool (name)
  (seecer-prelude::draw name '(nil t) nil))

(defun sym-real (name &optional low high)
  ;; Bounds as seecer has them (floats are exact rationals there): the domain is the usual
  ;; values inside the bounds, plus the bounds, their midpoint and quarter points.
  (let* ((low (and low (rational low)))
         (high (and high (rational high)))
         (extra (remove nil (list low high (and low high (/ (+ low high) 2))
                                  (and low high (+ low (/ (- high low) 4)))
                                  (and low high (- high (/ (- high low) 4))))))
         (domain (remove-if (lambda (v) (or (and low (< v low)) (and high (> v high))))
                            (sort (remove-duplicates (append '(-2 -1 -1/2 0 1/2 1 2) extra)) #'<)))
         (v (seecer-prelude::draw name (or domain (list (or low high 0))) 0)))
    (when (and low (< v low)) (seecer-prelude::prune))
    (when (and high (> v high)) (seecer-prelude::prune))
    v))

(defun assume (test)
  (unless test (seecer-prelude::prune))
  nil)

(defmacro assert (test &optional places message &rest args)
  (declare (ignore places args))
  `(unless ,test
     (seecer-prelude::violate
      "assert"
      ,(or message
           (cl:format nil "assertion ~a failed"
                      (string-downcase (let ((*print-pretty* nil)) (prin1-to-string test))))))))

(defmacro defvar (name &optional (value nil value-p) doc)
  ;; Common Lisp's defvar: it assigns only an unbound variable (the value form is then not
  ;; evaluated) and without a value leaves it unbound; a --set value counts as the value.
  ;; reset-plan-state unbinds the plan's variables before every run.
  (declare (ignore doc))
  `(progn
     (declaim (special ,name))
     (unless (boundp ',name)
       (seecer-prelude::initial-defvar ',name ,value-p (lambda () ,value)))
     ',name))

(defmacro defparameter (name value &optional doc)
  (declare (ignore doc))
  `(cl:defparameter ,name (seecer-prelude::initial ',name (lambda () ,value))))

(defun format (dest control &rest args)
  ;; Output is not part of a plan's meaning: (format t …) prints nothing, but its control
  ;; string is still run (to a string), so that it signals what the real call would.
  (let ((s (handler-case (apply #'cl:format nil control args)
             (sb-format:format-error ()
               (cl:error "format error in control string: ~a" control)))))
    (if (null dest) s nil)))

(defmacro define-condition (name parents slots &rest options)
  `(progn
     ,@(when (assoc :report options) `((setf (gethash ',name cpl::*reported*) t)))
     (cl:define-condition ,name ,parents ,slots ,@options)))

(defun load (file)
  (let* ((path (merge-pathnames file seecer-prelude::*dir*))
         (seecer-prelude::*dir* (make-pathname :name nil :type nil :defaults path)))
    (cl:load path)))

;;; ---------------------------------------------------------------- CPL

(in-package :cram-language)

;; The concurrent forms in textual order (seecer's --par one): par runs every branch and
;; returns the first one's value; pursue's first branch finishes first (the others never
;; start); try-all tries its branches in order until one succeeds (its composite-failure
;; lists the failures in reverse textual order, as CRAM's; try-in-order's in textual order).
;; As in CRAM, they signal an error outside a plan (a top-level). (CRAM also rejects a
;; top-level inside another, which seecer does not model: the paper's Wumpus plans nest them.)
(defvar *in-plan* nil)
(defmacro require-plan (name)
  `(unless *in-plan* (error ,(format nil "'~a' form not inside a plan." name))))
(defmacro as-plan (&body body)
  `(let ((*in-plan* t)) ,@body))
(defmacro par (&body body) `(progn (require-plan par) ,(when body `(prog1 ,@body))))
(defmacro pursue (&body body) `(progn (require-plan pursue) ,(first body)))
(defmacro seq (&body body) `(progn ,@body))
(defmacro top-level (&body body) `(as-plan ,@body))
(defun split-head (body)
  "A docstring and declarations, which stay in front of a CRAM function's body, and the rest."
  (let ((head (loop while (or (and (stringp (car body)) (cdr body))
                              (and (consp (car body)) (eq (caar body) 'declare)))
                    collect (pop body))))
    (values head body)))
;; CRAM runs a def-cram-function as a task of the running plan: called while none runs, it
;; signals a type-error (NIL is not a TASK-TREE-NODE). Its thread (which sees the global
;; values of specials and not its caller's catch tags and blocks) is not modelled here.
(defmacro def-cram-function (name lambda-list &body body)
  (multiple-value-bind (head body) (split-head body)
    `(defun ,name ,lambda-list ,@head
       (unless *in-plan* (error 'type-error :datum nil :expected-type 'task-tree-node))
       ,@body)))
(defmacro def-top-level-cram-function (name lambda-list &body body)
  (multiple-value-bind (head body) (split-head body)
    `(defun ,name ,lambda-list ,@head (as-plan ,@body))))

;;; Failure handling, as cram-language's failures.lisp defines it (without tasks, logging and
;;; the Lisp-error envelope): plan-failure is a serious-condition, not an error, so an `error`
;;; clause does not catch it. A failure no handler takes is an unhandled-failure violation
;;; where it was signalled (CRAM's top level would re-signal it).

(define-condition plan-failure (serious-condition) ())
(define-condition simple-plan-failure (simple-condition plan-failure) ())
(define-condition composite-failure (plan-failure)
  ((failures :initform nil :initarg :failures :reader composite-failures)))

(defvar *reported* (make-hash-table)
  "The plan's condition types with a :report (seecer-user's define-condition records them).")

(defun signal-failure (c)
  (signal c)
  ;; A condition without a report prints as `Condition PKG::TYPE was signalled.`, naming the
  ;; plan's package: seecer's message is then the type alone.
  (seecer-prelude::violate "unhandled-failure"
                           (if (or (typep c 'simple-condition) (loop for k being the hash-keys of *reported* thereis (typep c k)))
                               (cl:format nil "unhandled failure ~a: ~a" (type-of c) c)
                               (cl:format nil "unhandled failure ~a" (type-of c)))))

(defun fail (&rest args)
  (signal-failure
   (cond ((null args) (make-condition 'simple-plan-failure :format-control "Plan failure."
                                                           :format-arguments nil))
         ((stringp (car args)) (make-condition 'simple-plan-failure :format-control (car args)
                                                                    :format-arguments (cdr args)))
         (t (apply #'make-condition args)))))

(defmacro with-failure-handling (clauses &body body)
  (let ((tag (gensym "WFH"))
        (clauses (loop for clause in clauses
                       if (and (listp (car clause)) (eql (caar clause) 'or))
                         append (loop for type in (rest (car clause)) collect (cons type (cdr clause)))
                       else collect clause)))
    `(block nil
       (tagbody ,tag
          (flet ((retry () (go ,tag)))
            (declare (ignorable (function retry)))
            (handler-bind
                ,(loop for (type lambda-list . clause-body) in clauses
                       collect `(,type (lambda ,lambda-list ,@clause-body)))
              (return (progn ,@body))))))))

(defmacro with-retry-counters (counter-definitions &body body)
  (let ((counters (mapcar (lambda (d) (cons (car d) (gensym (symbol-name (car d)))))
                          counter-definitions)))
    `(let ,(mapcar (lambda (c) (list (cdr c) (second (assoc (car c) counter-definitions)))) counters)
       (macrolet ((do-retry (counter &body body)
                    (let ((name (cdr (assoc counter ',counters))))
                      `(when (> ,name 0) (decf ,name) ,@body)))
                  (get-counter (counter) (cdr (assoc counter ',counters)))
                  (reset-counter (counter)
                    `(setf ,(cdr (assoc counter ',counters))
                           ,(second (assoc counter ',counter-definitions)))))
         ,@body))))

(defmacro try-in-order (&body forms)
  (let ((failures (gensym "FAILURES")))
    `(block nil
       (let ((,failures (list)))
         ,@(mapcar (lambda (form)
                     `(handler-case (return ,form)
                        (plan-failure (err) (push err ,failures))))
                   forms)
         (signal-failure (make-condition 'composite-failure :failures (reverse ,failures)))))))

(defmacro try-all (&body forms)
  (let ((failures (gensym "FAILURES")) (done (gensym "TRY-ALL")))
    `(block ,done
       (require-plan try-all)
       (let ((,failures (list)))
         ,@(mapcar (lambda (form)
                     `(handler-case (return-from ,done ,form)
                        (plan-failure (err) (push err ,failures))))
                   forms)
         ;; CRAM lists them in reverse textual order (its child tasks are consed up).
         (signal-failure (make-condition 'composite-failure :failures ,failures))))))

(in-package :cram-designators)

(defstruct (designator (:constructor make-designator (kind props))) kind props)

;; A property value as cram-designators' parse-key-value-pairs makes it when the macro expands
;; (without its expansion-time lookup of bound symbols, which seecer rejects): ?vars are
;; evaluated, keywords, t and nil are themselves, other symbols become keywords, a nested
;; (a ...) is a designator, any other list is the list of its parsed elements, at any depth.
(defun property-value-form (v)
  (cond ((and (consp v) (symbolp (car v)) (member (symbol-name (car v)) '("A" "AN") :test #'string=))
         `(a ,@(cdr v)))
        ((consp v) `(list ,@(mapcar #'property-value-form v)))
        ((keywordp v) v)
        ((eq v t) t)
        ((null v) nil)
        ((and (symbolp v) (char= (char (symbol-name v) 0) #\?)) v)
        ((symbolp v) (intern (symbol-name v) :keyword))
        (t v)))

(defmacro a (kind &rest props)
  `(make-designator ',(intern (symbol-name kind) :keyword)
                    (list ,@(loop for (k v) in props
                                  collect `(cons ,(intern (symbol-name k) :keyword) ,(property-value-form v))))))

(defmacro an (kind &rest props) `(a ,kind ,@props))

(defun desig-prop-value (d key)
  (cdr (assoc key (designator-props d))))

;;; ---------------------------------------------------------------- driver

(in-package :seecer-prelude)

(defvar *overrides* nil)   ; alist symbol-name → value

;;; A --set value is a form that replaces the initial value form, evaluated where the
;;; defvar/defparameter is (as seecer compiles it: `--set l=(list 3 4)` is a list, `--set
;;; mode=fast` reads the variable FAST).
(defun initial (name thunk)
  (let ((o (assoc (symbol-name name) *overrides* :test #'string-equal)))
    (if o (eval (cdr o)) (funcall thunk))))

(defun initial-defvar (name value-p thunk)
  "Binds the unbound NAME to its --set value, else to THUNK's value if the defvar has one."
  (let ((o (assoc (symbol-name name) *overrides* :test #'string-equal)))
    (cond (o (setf (symbol-value name) (eval (cdr o))))
          (value-p (setf (symbol-value name) (funcall thunk))))))

(defun read-value (text)
  (let ((*package* (find-package :seecer-user))
        (*read-eval* nil))
    (read-from-string text)))

(defun classify (e)
  (typecase e
    (division-by-zero (values "division-by-zero" ""))
    (unbound-variable (values "undefined-variable" ""))
    (undefined-function (values "unknown-function" ""))
    (type-error (values "type-error" ""))
    (program-error (values "arity" ""))
    ;; SBCL's uncaught throw; seecer words it the same way.
    (control-error (values "error" (let ((*package* (find-package :seecer-user)))
                                     (cl:format nil "throw to tag ~s: no catch is waiting"
                                                (first (ignore-errors (simple-condition-format-arguments e)))))))
    ;; The message as the plan's code would print it: symbols relative to its package.
    (simple-error (values "error" (handler-case (let ((*package* (find-package :seecer-user)))
                                                  (apply #'cl:format nil (simple-condition-format-control e)
                                                         (simple-condition-format-arguments e)))
                                    (error () ""))))
    (t (values "lisp-error" (cl:format nil "~a" (type-of e))))))

(defvar *baseline* nil)   ; the symbols of seecer-user before any run

(defun plan-symbols ()
  (let ((pkg (find-package :seecer-user)) (out nil))
    (do-symbols (s pkg)
      (when (eq (symbol-package s) pkg) (push s out)))
    out))

(defun reset-plan-state ()
  "Forgets the functions and global values earlier runs defined, so that every run starts
as a fresh `sbcl --script PLAN` would (a call before the plan's defun stays undefined)."
  (dolist (s (plan-symbols))
    (unless (member s *baseline*)
      (when (fboundp s) (fmakunbound s))
      (when (and (boundp s) (not (constantp s))) (makunbound s)))))

(defun run-once (plan)
  (reset-plan-state)
  (setf *pos* 0 *counts* nil)
  (let ((out *standard-output*))
    (multiple-value-bind (kind message)
        (catch 'prune
         (catch 'violation
          (handler-case
              (let ((*standard-output* (make-broadcast-stream))
                    (*error-output* (make-broadcast-stream))
                    (*terminal-io* (make-two-way-stream (make-concatenated-stream)
                                                        (make-broadcast-stream)))
                    (*package* (find-package :seecer-user))
                    (*dir* (make-pathname :name nil :type nil :defaults (merge-pathnames plan))))
                (cl:load plan)
                :ok)
            (error (e) (classify e)))))
      (cond ((eq kind :ok) (write-line "OK" out))
            ((eq kind :pruned) (write-line "PRUNED" out))
            (t (cl:format out "VIOLATION~c~a~c~a~%" #\Tab kind #\Tab
                          (substitute #\Space #\Newline (or message ""))))))
    (finish-output out)))

(defun parse-assignment (line)
  (let ((out nil) (start 0))
    (loop
      (let* ((sp (position #\Space line :start start))
             (item (subseq line start sp)))
        (when (plusp (length item))
          (let ((eq (position #\= item)))
            (push (cons (subseq item 0 eq) (read-value (subseq item (1+ eq)))) out)))
        (if sp (setf start (1+ sp)) (return))))
    out))

(defun compile-mode-p (plan)
  "Whether PLAN has a line starting with `;; sbcl: compile`."
  (with-open-file (in plan)
    (loop for line = (read-line in nil)
          while line
          thereis (eql 0 (search ";; sbcl: compile" line)))))

(defun main (args)
  (destructuring-bind (mode plan &rest sets) args
    (setf *overrides*
          (loop for s in sets
                for eq = (position #\= s)
                collect (cons (cl:format nil "*~a*" (subseq s 0 eq)) (read-value (subseq s (1+ eq))))))
    ;; `:interpret` ignores type declarations (SBCL's `loop` declares its `by` step
    ;; positive); a plan with the line `;; sbcl: compile` runs as `sbcl --script` runs
    ;; files, in `:compile` mode, which checks them.
    (setf sb-ext:*evaluator-mode* (if (compile-mode-p plan) :compile :interpret))
    (setf *baseline* (plan-symbols))
    (cond ((string= mode "enumerate")
           (setf *mode* :enumerate)
           (setf (fill-pointer *trail*) 0)
           (loop do (run-once plan) while (advance)))
          ((string= mode "replay")
           (setf *mode* :replay)
           (loop for line = (read-line *standard-input* nil)
                 while line
                 do (setf *given* (parse-assignment line))
                    (run-once plan)))
          ((string= mode "brute")
           (setf *mode* :enumerate)
           (setf (fill-pointer *trail*) 0)
           (brute plan))
          (t (error "unknown mode ~a" mode)))))

;;; ---------------------------------------------------------------- brute force

(defun read-forms (path)
  "The top-level forms of PATH, with each top-level (load \"FILE\") replaced by FILE's forms
(read relative to PATH's directory, at most 100 files deep)."
  (labels ((walk (path depth)
             (when (> depth 100) (error "load nesting deeper than 100 files"))
             (let ((dir (make-pathname :name nil :type nil :defaults path))
                   (*package* (find-package :seecer-user))
                   (*read-eval* nil)
                   (out nil))
               (with-open-file (in path)
                 (loop for form = (read in nil in)
                       until (eq form in)
                       do (if (and (consp form) (string= (symbol-name (car form)) "LOAD")
                                   (stringp (second form)) (null (cddr form)))
                              (setf out (revappend (walk (merge-pathnames (second form) dir) (1+ depth)) out))
                              (push form out))))
               (nreverse out))))
    (walk (merge-pathnames path) 0)))

(defun brute (plan)
  "Every assignment of PLAN's syms, running PLAN compiled once; prints the summary line."
  (let* ((forms (read-forms plan))
         (out *standard-output*)
         (ok 0) (pruned 0) (violations 0) (runs 0)
         (plan-syms (remove-if (lambda (s) (member s *baseline*)) (plan-symbols))))
    ;; Globals are special before the body is compiled, as the top-level defvars would make
    ;; them for the forms after them.
    (dolist (f forms)
      (when (and (consp f) (member (symbol-name (car f)) '("DEFVAR" "DEFPARAMETER") :test #'string=))
        (proclaim `(special ,(second f)))))
    (let* ((*dir* (make-pathname :name nil :type nil :defaults (merge-pathnames plan)))
           (body (let ((*error-output* (make-broadcast-stream)))
                   (compile nil `(lambda () ,@forms))))
           (start (get-internal-real-time)))
      (loop
        ;; The plan's symbols are all read by now: unbind them without walking the package.
        (dolist (s plan-syms)
          (when (and (boundp s) (not (constantp s))) (makunbound s)))
        (setf *pos* 0 *counts* nil)
        (incf runs)
        (let ((kind (catch 'prune
                      (handler-case
                          (let ((*standard-output* (make-broadcast-stream))
                                (*package* (find-package :seecer-user)))
                            (funcall body)
                            :ok)
                        (error () :violation)))))
          (case kind
            (:ok (incf ok))
            (:pruned (incf pruned))
            (t (incf violations))))
        (unless (advance) (return)))
      (cl:format out "RUNS ~d OK ~d PRUNED ~d VIOLATIONS ~d MS ~d~%" runs ok pruned violations
                 (round (* 1000 (- (get-internal-real-time) start)) internal-time-units-per-second))
      (finish-output out))))

(let ((args (cdr sb-ext:*posix-argv*)))
  (when (and args (member (first args) '("enumerate" "replay" "brute") :test #'string=))
    (main args)))
