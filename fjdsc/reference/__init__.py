"""Desired link trajectories q_d(t) with their first two derivatives (Assumption 3), and link-side disturbances.

Every reference is a ``Reference``: ``sample(t)`` gives (q_d, q̇_d, q̈_d) as numbers, ``sample(t, ops)`` the
same expressions on CasADi symbols for the compiled engines. The paper's sinusoid and the Fourier-series
excitation of identification (``ExcitationReference``) are closed-form; planned (``MoveReference``: ruckig's
jerk-limited moves), interpolated and recorded trajectories are ``PiecewisePolynomialReference`` pieces.
"""

from fjdsc.reference.base import Reference, ramped, smoothstep5
from fjdsc.reference.disturbance import SinusoidDisturbance
from fjdsc.reference.disturbance_file import SampledDisturbance, read_disturbance
from fjdsc.reference.excitation import ExcitationReference, draw_excitation
from fjdsc.reference.file import read_trajectory
from fjdsc.reference.move import MoveReference, plan_move
from fjdsc.reference.piecewise import PiecewisePolynomialReference, quintic_hermite
from fjdsc.reference.sinusoid import SinusoidReference
from fjdsc.reference.waypoints import waypoints

__all__ = ["ExcitationReference", "MoveReference", "PiecewisePolynomialReference", "Reference", "SampledDisturbance",
           "SinusoidDisturbance", "SinusoidReference", "draw_excitation", "plan_move", "quintic_hermite", "ramped",
           "read_disturbance", "read_trajectory", "smoothstep5", "waypoints"]
