"""Teaching by demonstration: a smooth trajectory through recorded joint readings.

* :mod:`solvers.recording.fit`: a least-squares cubic spline with knot
  refinement until it stays within a tolerance of every reading.
"""

from solvers.recording.fit import RecordingFit, deviations, fit_recording

__all__ = ["RecordingFit", "deviations", "fit_recording"]
