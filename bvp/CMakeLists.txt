# bvp/: a general two-point boundary-value solver (collocation, KINSOL Newton) and the conduction
# problem of paper Section 3.2. Not yet built: see issue 3.
