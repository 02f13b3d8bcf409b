"""Post-processing of railway vehicle dynamics to the standards (docs/post.md): spectra and
filters, Sperling's index (GB/T 5599), EN 12299 comfort (weightings, N_MV, Cc) and ISO 2631-1
weighted r.m.s., running safety (Y/Q, dQ/Q0, sum Y against Prud'homme, Nadal; EN 14363 or
GB/T 5599 statistics) and stability (GB/T 5599 frame acceleration, EN 14363 sum-Y r.m.s.).

Every function takes a numpy array with its sampling rate ``fs`` or an ``xarray.DataArray`` with
a ``time`` coordinate (measured data too); :func:`evaluate` does all of it for a raildyn run.
"""

from __future__ import annotations

from raildyn.post.comfort import ComfortIndex, comfort_index, continuous_comfort, iso2631_total, iso2631_weighted_rms
from raildyn.post.whole_run import assess, evaluate, travelled
from raildyn.post.filters import band_pass, low_pass
from raildyn.post.octave import ThirdOctaveBands, third_octave_bands
from raildyn.post.result import Assessment, to_dataset
from raildyn.post.safety import (assess_derailment, assess_lateral_force, assess_nadal, assess_unloading,
                                 derailment_quotient, nadal_limit, prudhomme_limit, wheel_unloading)
from raildyn.post.spectra import Spectrum, amplitude_spectrum, fit_sinusoid, psd
from raildyn.post.sperling import SperlingResult, frequency_correction, sperling_index
from raildyn.post.stability import FrameStability, SumYInstability, frame_lateral_stability, sum_y_instability
from raildyn.post.statistics import percentile, sliding_mean, sliding_rms
from raildyn.post.weightings import WEIGHTINGS, Weighting, apply_weighting, weighting

__all__ = [
    "Assessment", "ComfortIndex", "FrameStability", "SperlingResult", "Spectrum", "SumYInstability",
    "ThirdOctaveBands", "WEIGHTINGS", "Weighting", "amplitude_spectrum", "apply_weighting", "assess",
    "assess_derailment", "assess_lateral_force", "assess_nadal", "assess_unloading", "band_pass", "comfort_index",
    "continuous_comfort", "derailment_quotient", "evaluate", "fit_sinusoid", "frame_lateral_stability",
    "frequency_correction", "iso2631_total", "iso2631_weighted_rms", "low_pass", "nadal_limit", "percentile",
    "prudhomme_limit", "psd", "sliding_mean", "sliding_rms", "sperling_index", "sum_y_instability",
    "third_octave_bands", "to_dataset", "travelled", "weighting", "wheel_unloading",
]
