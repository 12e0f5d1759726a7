"""Evaluating individuals: their files, the ``convert`` and ``simulate`` programs and their
pools, the best's validation and the preflight."""
