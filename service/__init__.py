"""waypath HTTP service: thin FastAPI layer over :mod:`solvers`."""
