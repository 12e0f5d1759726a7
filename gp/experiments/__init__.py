"""The experiment tools around GP runs: ``gp compare`` (controllers flown on configurations,
their statistics, tables, report and charts) and ``gp multirun`` (many runs aggregated).

They use the engine (:mod:`gp`) and the programs; the engine never imports them.
"""
