"""Spectra of a sampled signal.

**Power spectral density** (:func:`psd`): Welch's method (scipy.signal.welch). The signal is cut
into segments of `segment` seconds (default 8 s, at most the whole signal) overlapping by
`overlap` (default 50 %), each segment's mean is removed, it is multiplied by a Hann window, its
periodogram is scaled to a one-sided density [unit^2/Hz] (the window's energy divided out), and
the periodograms are averaged (arithmetic mean). Parseval: the integral of the density over
0...fs/2 equals the variance of the signal (checked on white noise in the tests and the
verification manual). Resolution df = fs / (samples per segment).

**Amplitude spectrum** (:func:`amplitude_spectrum`): one FFT of the whole signal (mean removed),
scaled so that a sinusoid a sin(2 pi f t) whose frequency is on a bin shows its amplitude a
(single-sided peak amplitude: 2 |X_k| / sum(w), the DC and Nyquist bins |X_k| / sum(w)). The
window defaults to rectangular ("boxcar": exact amplitudes on bins, leakage off them); any
scipy window name is accepted and its coherent gain sum(w) is divided out.

**Sinusoid at a known frequency** (:func:`fit_sinusoid`): least squares of y(t) ~ a sin(2 pi f t)
+ b cos(2 pi f t) + c over the given samples; returns the complex amplitude a + i b, so that the
fitted sinusoid is |a + i b| sin(2 pi f t + arg(a + i b)): the steady-state gain and phase of a
response to a sin(2 pi f t) input. Exact (to round-off) for a pure sinusoid plus a constant;
over whole periods it is the Fourier coefficient at f.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raildyn.errors import ModelError
from raildyn.post.signals import sampled


@dataclass(frozen=True)
class Spectrum:
    frequency: np.ndarray  # [Hz], (n,)
    values: np.ndarray  # (n,): density [unit^2/Hz] or amplitude [unit]
    kind: str  # "psd" or "amplitude"
    method: str  # how it was formed, in words
    resolution: float  # [Hz]
    averages: int = 1  # segments averaged

    def band_power(self, low: float, high: float) -> float:
        """Integral of a density over [low, high] [unit^2] (bins as rectangles of width df
        centred on their frequency, partial bins pro rata)."""
        if self.kind != "psd":
            raise ModelError(f"spectrum: field 'kind' = {self.kind!r}: expected 'psd' for a band power")
        df = self.resolution
        lo = np.clip(self.frequency - df / 2, low, high)
        hi = np.clip(self.frequency + df / 2, low, high)
        return float(np.sum(self.values * (hi - lo)))


def psd(signal, fs: float | None = None, segment: float = 8.0, overlap: float = 0.5, window: str = "hann",
        name: str = "signal") -> Spectrum:
    """One-sided power spectral density by Welch's method (see the module's notes)."""
    from scipy.signal import welch

    x, fs = sampled(signal, fs, name)
    if not 0.0 <= overlap < 1.0:
        raise ModelError(f"{name}: field 'overlap' = {overlap!r}: expected a fraction in [0, 1)")
    if not segment > 0:
        raise ModelError(f"{name}: field 'segment' = {segment!r}: expected a positive duration [s]")
    nperseg = int(min(x.size, max(8, round(segment * fs))))
    noverlap = int(round(overlap * nperseg))
    f, p = welch(x, fs=fs, window=window, nperseg=nperseg, noverlap=noverlap, detrend="constant",
                 scaling="density", average="mean")
    averages = 1 + (x.size - nperseg) // (nperseg - noverlap)
    method = (f"Welch: {nperseg} samples ({nperseg / fs:g} s) per segment, {window} window, {overlap:.0%} overlap, "
              f"mean of {averages} periodograms, segment means removed, one-sided density")
    return Spectrum(f, p, "psd", method, fs / nperseg, averages)


def amplitude_spectrum(signal, fs: float | None = None, window: str = "boxcar", name: str = "signal") -> Spectrum:
    """Single-sided peak-amplitude spectrum of the whole signal (see the module's notes)."""
    from scipy.signal import get_window

    x, fs = sampled(signal, fs, name)
    n = x.size
    w = get_window(window, n, fftbins=True)
    spectrum = np.abs(np.fft.rfft((x - x.mean()) * w)) / np.sum(w)
    spectrum[1:(n + 1) // 2] *= 2.0  # the Nyquist bin (n even) and DC have no mirror image
    f = np.fft.rfftfreq(n, 1.0 / fs)
    return Spectrum(f, spectrum, "amplitude", f"one FFT of {n} samples, {window} window, mean removed, "
                    "single-sided peak amplitude", fs / n)


def fit_sinusoid(time, values, frequency: float) -> complex:
    """Complex amplitude a + i b of the sinusoid at `frequency` [Hz] in `values` sampled at
    `time` [s] (least squares with a constant; see the module's notes)."""
    t = np.asarray(time, dtype=float)
    y = np.asarray(values, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size < 3:
        raise ModelError(f"sinusoid fit: fields 'time' ({t.shape}) and 'values' ({y.shape}): expected two 1-D arrays "
                         "of the same length, at least 3 samples")
    if not (np.isfinite(frequency) and frequency > 0):
        raise ModelError(f"sinusoid fit: field 'frequency' = {frequency!r} is invalid: expected a frequency > 0 [Hz]")
    w = 2 * np.pi * float(frequency) * t
    (a, b, _), *_ = np.linalg.lstsq(np.column_stack([np.sin(w), np.cos(w), np.ones_like(t)]), y, rcond=None)
    return complex(a, b)
