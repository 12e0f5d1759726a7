"""A run on disk: its directory, checkpoint and lock, the whole run (:mod:`gp.run.runner`),
its finish and NSGA-II front, and the checks before a resume."""
