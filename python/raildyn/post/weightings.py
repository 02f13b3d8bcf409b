"""Frequency weightings of EN 12299 (Wb, Wc, Wd, Wp) and ISO 2631-1 (Wk; its Wc and Wd are EN
12299's), as analogue transfer functions and applied to sampled signals.

With s = j 2 pi f, w_i = 2 pi f_i, the weighting is H = K H_h H_l H_t H_s:

    band-limiting high-pass  H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)          (H_h = 1 if f1 = 0)
    band-limiting low-pass   H_l = w2^2 / (s^2 + w2 s / Q2 + w2^2)
    a-v transition           H_t = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)
    upward step              H_s = (w6 / w5)^2 (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)
                                                                     (H_s = 1 without f5, f6)

Parameters (EN 12299 [SRC x2 in ../shared/reference/README.md], Q1 = Q2 = 1/sqrt(2)):

    Wb  f1 0.4, f2 100, f3 16, f4 16, Q4 0.63, f5 2.5, Q5 0.8, f6 4, Q6 0.8, K 0.4   vertical
    Wc  f1 0.4, f2 100, f3 8,  f4 8,  Q4 0.63,                            K 1     seat back
    Wd  f1 0.4, f2 100, f3 2,  f4 2,  Q4 0.63,                            K 1     horizontal
    Wp  f1 0,   f2 100, f3 2,  f4 2,  Q4 0.63,                            K 1     (f1 = 0: no high-pass)

The normalisation of H_s: here it is 1 at low frequency and (f6/f5)^2 at high frequency, so K is
the gain below the step (BS 6841's convention). Taken for EN 12299 because then Wb's plateau,
K (f6/f5)^2 = 0.4 * 2.56 = 1.024, is exactly ISO 2631-4's K for Wb, whose H_s is normalised to 1
at high frequency [DERIVED consistency check; EN 12299's own text not seen]. ISO 2631-1:1997
(Annex A) normalises H_s that way too and uses Wc and Wd with the parameters above; its vertical
weighting for comfort and health is Wk: f1 0.4, f2 100, f3 12.5, f4 12.5, Q4 0.63, f5 2.37, Q5
0.91, f6 3.35, Q6 0.91, K 1 in its normalisation, (2.37/3.35)^2 in this one [the ISO 8041 parameter
table of the reference README, SRC x 2; it reproduces ISO 8041-1 Annex B's factors at the 31 band
centres 0.1-100 Hz to their four-digit rounding and ISO 2631-1 Table 3 at the nominal 1/3-octave
frequencies within 0.3 %; verification cases ``post.weighting.iso8041`` and ``iso2631``, which
check Wc and Wd the same way]. BS 6841's Wb has other Q values and is not provided.

**Digital realisation** (:func:`apply_weighting`): in the frequency domain. The signal is zero-
padded by the filter's settling time (30 time constants of its slowest pole: the wrap-around of
the impulse response is below e^-30), transformed (real FFT), multiplied by H(j 2 pi f) at every
bin and transformed back. This is the causal analogue filter, started at rest, applied to the
band-limited signal: magnitude and phase are exact at every bin up to the Nyquist frequency (at
the Nyquist bin itself only the real part of H is kept), with no frequency warping - unlike the
bilinear transform, whose error grows towards fs/2 (a 100 Hz corner at 250 Hz sampling could
not be pre-warped). Checked: a sinusoid's steady-state gain and phase against H within 1e-6
up to 0.45 fs (tests, verification manual ``post.weighting.digital``). Memory: about 50 bytes
per sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from raildyn.errors import ModelError
from raildyn.post.signals import like, sampled

Q12 = 1.0 / math.sqrt(2.0)
SETTLING_TIME_CONSTANTS = 30.0


@dataclass(frozen=True)
class Weighting:
    """Parameters of one weighting [Hz]; f5 = f6 = None: no upward step; f1 = 0: no high-pass."""

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    k: float
    standard: str
    f5: float | None = None
    q5: float | None = None
    f6: float | None = None
    q6: float | None = None
    q1: float = Q12
    q2: float = Q12

    def factors(self, f) -> dict[str, np.ndarray]:
        """The four factors H_h, H_l, H_t, H_s at the frequencies `f` [Hz] (complex)."""
        s = 2j * np.pi * np.asarray(f, dtype=float)
        w = {i: 2 * np.pi * v for i, v in ((1, self.f1), (2, self.f2), (3, self.f3), (4, self.f4),
                                          (5, self.f5), (6, self.f6)) if v is not None}
        one = np.ones_like(s)
        high = s**2 / (s**2 + w[1] * s / self.q1 + w[1] ** 2) if self.f1 > 0 else one
        low = w[2] ** 2 / (s**2 + w[2] * s / self.q2 + w[2] ** 2)
        transition = (1 + s / w[3]) / (1 + s / (self.q4 * w[4]) + s**2 / w[4] ** 2)
        if self.f5 is None:
            step = one
        else:
            rise = (s**2 + w[5] * s / self.q5 + w[5] ** 2) / (s**2 + w[6] * s / self.q6 + w[6] ** 2)
            step = (w[6] / w[5]) ** 2 * rise
        return {"high_pass": high, "low_pass": low, "transition": transition, "step": step}

    def response(self, f) -> np.ndarray:
        """H(j 2 pi f) = K H_h H_l H_t H_s (complex, dimensionless)."""
        h = self.factors(f)
        return self.k * h["high_pass"] * h["low_pass"] * h["transition"] * h["step"]

    def magnitude(self, f) -> np.ndarray:
        return np.abs(self.response(f))

    def poles(self) -> np.ndarray:
        """Poles of H [rad/s]."""
        quads = [(1.0, 2 * np.pi * self.f2 / self.q2, (2 * np.pi * self.f2) ** 2),
                 (1.0, 2 * np.pi * self.f4 / self.q4, (2 * np.pi * self.f4) ** 2)]
        if self.f1 > 0:
            quads.append((1.0, 2 * np.pi * self.f1 / self.q1, (2 * np.pi * self.f1) ** 2))
        if self.f6 is not None:
            quads.append((1.0, 2 * np.pi * self.f6 / self.q6, (2 * np.pi * self.f6) ** 2))
        return np.concatenate([np.roots(q) for q in quads])

    def settling_time(self) -> float:
        """SETTLING_TIME_CONSTANTS times the slowest pole's time constant [s]."""
        return SETTLING_TIME_CONSTANTS / float(np.min(-self.poles().real))


_EN = "EN 12299:2009, Annex A (weighting filters)"
WEIGHTINGS: dict[str, Weighting] = {
    "Wb": Weighting("Wb", 0.4, 100.0, 16.0, 16.0, 0.63, 0.4, _EN, f5=2.5, q5=0.8, f6=4.0, q6=0.8),
    "Wc": Weighting("Wc", 0.4, 100.0, 8.0, 8.0, 0.63, 1.0, _EN + "; = ISO 2631-1 Wc"),
    "Wd": Weighting("Wd", 0.4, 100.0, 2.0, 2.0, 0.63, 1.0, _EN + "; = ISO 2631-1 Wd"),
    "Wp": Weighting("Wp", 0.0, 100.0, 2.0, 2.0, 0.63, 1.0, _EN),
    "Wk": Weighting("Wk", 0.4, 100.0, 12.5, 12.5, 0.63, (2.37 / 3.35) ** 2,
                    "ISO 2631-1:1997 / ISO 8041-1 parameters (reference README)",
                    f5=2.37, q5=0.91, f6=3.35, q6=0.91),
}


def weighting(name: str) -> Weighting:
    if name not in WEIGHTINGS:
        raise ModelError(f"frequency weighting: field 'name' = {name!r} is unknown: expected one of "
                         f"{sorted(WEIGHTINGS)}")
    return WEIGHTINGS[name]


def apply_weighting(signal, name: str, fs: float | None = None, signal_name: str = "signal"):
    """`signal` weighted by `name` (Wb, Wc, Wd, Wp, Wk) in the frequency domain (module notes)."""
    from scipy.fft import irfft, next_fast_len, rfft, rfftfreq

    w = weighting(name)
    x, fs = sampled(signal, fs, signal_name)
    pad = int(math.ceil(w.settling_time() * fs))
    nfft = next_fast_len(x.size + pad, real=True)
    y = irfft(rfft(x, nfft) * w.response(rfftfreq(nfft, 1.0 / fs)), nfft)[: x.size]
    return like(signal, y, weighting=f"{name} ({w.standard}), frequency-domain realisation")
