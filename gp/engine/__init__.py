"""The GP algorithm: trees, initialisation, operators, selection, the steady-state loop,
islands and NSGA-II. No files, no processes: the loop asks an evaluator (:mod:`gp.engine.jobs`).
"""
