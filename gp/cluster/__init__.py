"""Evaluations and flights on a Dask cluster (``--cluster``)."""
