"""Shared translation of a certified motion into the wire's trajectory body."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from schemas import Check, Diagnostics, Verification
from schemas.trajectories import Samples
from solvers.certificate import Certificate
from solvers.trajectory import CertifiedMotion

__all__ = ["body_fields", "verification_model"]


def _finite_or_none(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _optional(value: float | None) -> float | None:
    return None if value is None else _finite_or_none(value)


def verification_model(certificate: Certificate) -> Verification:
    """The certificate on the wire (a value that is not a finite number is null)."""
    return Verification(
        ok=certificate.ok,
        tolerance=certificate.tolerance,
        checks=[
            Check(
                kind=c.kind,
                quantity=c.quantity,
                joint=c.joint,
                t=c.t,
                expected=c.expected,
                actual=_finite_or_none(c.actual),
                residual=_finite_or_none(c.residual),
                ok=c.ok,
                segment=c.segment,
                note=c.note,
                tolerance=_optional(c.tolerance),
                scale=_optional(c.scale),
                error=_optional(c.error),
            )
            for c in certificate.checks
        ],
    )


def body_fields(
    certified: CertifiedMotion, method: str, sample_rate: float = 0.0, max_samples: int = 0
) -> dict[str, Any]:
    """The trajectory body fields shared by every motion endpoint.

    The samples are ``certified.samples`` (:func:`solvers.trajectory.solve`
    samples); for a solver that does not sample yet (Cartesian, track, plans)
    they are taken here at ``sample_rate`` (none for 0). They stay numpy arrays
    inside ``Samples``; :mod:`service.answers` writes them.
    """
    if certified.samples is None:
        certified = certified.sampled(sample_rate, max_samples)
    motion = certified.motion
    traj = motion.trajectory
    s = certified.samples
    samples = None
    if s is not None:
        # the sampler's arrays as they are (shapes len(t) x dof by construction): no copy into
        # lists, no per-number validation; service.answers writes them (orjson)
        arrays: dict[str, Any] = {
            "t": s.t,
            "position": s.position,
            "velocity": s.velocity,
            "acceleration": s.acceleration,
        }
        samples = Samples.model_construct(**arrays)
    coefficients = np.where(traj.coefficients == 0.0, 0.0, traj.coefficients)  # no -0.0
    return {
        "method": method,
        "dof": traj.dof,
        "duration": traj.duration,
        "breakpoints": traj.breakpoints.tolist(),
        "coefficients": coefficients.tolist(),
        "samples": samples,
        "verification": verification_model(certified.certificate),
        "diagnostics": Diagnostics(
            formulation=motion.formulation,
            solver=motion.solver,
            status=motion.status,
            timings=motion.timings,
            iterations=motion.iterations,
            notes=motion.notes,
        ),
    }
