;;;; column-wise-faulty.lisp: the faulty Column-wise Plan (paper §IV-A2): Listing 8 without
;;;; the `not` of its line 9, so a stench that survives the shot counts as safe.
(load "wumpus-world.lisp")
(load "agent.lisp")

;; Listing 8.
(defun is-neighborhood-safe ()
  (if (perform (an action (type perceive) (signal breeze)))
      nil
      (if (perform (an action (type perceive) (signal stench)))
          (if *has-arrow*
              (progn
                (perform (an action (type shooting)))
                (setq *has-arrow* nil)
                (perform (an action (type perceive) (signal stench))))   ; the bug: no `not`
              nil)
          t)))

(load "column-wise-explore.lisp")

(cpl:top-level (column-wise))
