"""Verification of the post-processing (area ``post``, docs/post.md): Sperling's index of pure
sinusoids against the hand formula in every band of both directions, the weighting filters
against their transfer functions written out by hand and their digital realisation against the
analogue filter, Welch densities of sinusoids and white noise (Parseval), 1/3-octave bands, the
stability criteria on synthetic stable and unstable signals, percentiles of known distributions
and the closed-form limits."""

from __future__ import annotations

import math

import numpy as np

from raildyn import post
from raildyn.post import octave
from raildyn.verification import Check, case

AREA = "post"
README = "../shared/reference/README.md 'Ride comfort'"

# --- Sperling ---------------------------------------------------------------------------------------

#: bin frequencies of a 5 s window (multiples of 0.2 Hz) in every band of F(f), both sides of each edge
SPERLING_FREQUENCIES = {"vertical": (1.0, 4.0, 5.8, 6.0, 12.0, 19.8, 20.2, 30.0),
                        "lateral": (1.0, 4.0, 5.2, 5.6, 12.0, 25.8, 26.2, 30.0)}


def hand_sperling(amplitude: float, f: float, direction: str) -> float:
    """The reference written out from the README: W = 0.896 (A^3 F(f) / f)^0.1, A in cm/s^2."""
    if direction == "vertical":
        correction = 0.325 * f**2 if f < 5.9 else (400.0 / f**2 if f <= 20.0 else 1.0)
    else:
        correction = 0.8 * f**2 if f < 5.4 else (650.0 / f**2 if f <= 26.0 else 1.0)
    return 0.896 * ((100.0 * amplitude) ** 3 * correction / f) ** 0.1


@case("post.sperling.sinusoid", AREA, "Sperling's W of pure sinusoids in every band, both directions")
def sperling_sinusoids() -> list[Check]:
    fs, amplitude, duration = 200.0, 0.5, 15.0  # three 5 s windows
    t = np.arange(int(duration * fs)) / fs
    out = []
    for direction, frequencies in SPERLING_FREQUENCIES.items():
        for f in frequencies:
            r = post.sperling_index(amplitude * np.sin(2 * np.pi * f * t + 0.3), direction, fs)
            out.append(Check(f"post.sperling.{direction}.{f:g}Hz", AREA, f"W, {direction}, 0.5 m/s^2 at {f:g} Hz "
                             "(on a bin of the 5 s window)", hand_sperling(amplitude, f, direction), r.value, 1e-9,
                             f"hand formula, {README}: W = 0.896 (A^3 F(f)/f)^0.1; round-off only (the formula the "
                             "implementation evaluates; no published worked example was found)", relative=True,
                             kind="consistency"))
    return out


# --- weighting filters --------------------------------------------------------------------------------

WEIGHTING_FREQUENCIES = (0.1, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0, 150.0)


def hand_magnitude(w, f: float) -> float:
    """|H| as the product of the factors' magnitudes, each written in real arithmetic."""
    def second_order(numerator, fn, q):  # |numerator| / |fn^2 - f^2 + j f fn / q|
        return numerator / math.hypot(fn**2 - f**2, f * fn / q)
    high = 1.0 if w.f1 == 0 else second_order(f**2, w.f1, w.q1)
    low = second_order(w.f2**2, w.f2, w.q2)
    transition = math.hypot(1.0, f / w.f3) / math.hypot(1 - (f / w.f4) ** 2, f / (w.q4 * w.f4))
    step = 1.0
    if w.f5 is not None:
        step = (w.f6 / w.f5) ** 2 * math.hypot(w.f5**2 - f**2, f * w.f5 / w.q5) / math.hypot(w.f6**2 - f**2,
                                                                                          f * w.f6 / w.q6)
    return w.k * high * low * transition * step


@case("post.weighting.analytic", AREA, "weighting filters Wb and Wp against their transfer functions written out")
def weighting_analytic() -> list[Check]:
    """EN 12299's Wb and Wp, for which no published table of factors was found (reference README),
    against H = K H_h H_l H_t H_s written out in real arithmetic from their parameters: the same
    formula as the implementation, so a consistency check (round-off). Wc, Wd and Wk are checked
    against the standards' tables (post.weighting.iso8041, post.weighting.iso2631)."""
    out = []
    for name in ("Wb", "Wp"):
        w = post.WEIGHTINGS[name]
        for f in WEIGHTING_FREQUENCIES:
            out.append(Check(f"post.weighting.{name}.{f:g}Hz", AREA, f"|{name}| at {f:g} Hz", hand_magnitude(w, f),
                             float(w.magnitude(f)), 1e-12, f"H = K H_h H_l H_t H_s with {w.standard} parameters "
                             f"({README}), magnitudes in real arithmetic; round-off only", relative=True,
                             kind="consistency"))
    return out


def half_unit(value: float, digits: int) -> float:
    """Half a unit in the last of `digits` significant digits of `value`: a table's rounding."""
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(value))) - digits + 1)


#: ISO 8041-1:2017 Annex B (Tables B.1-B.3), design-goal factors at the exact band centres
#: f = 10^(n / 10) Hz, n = -10 ... 20, four significant digits (trailing zeros not printed), as
#: transcribed in jmrplens/phonometry (reference README, "Independent values for checks")
ISO8041_TABLES = {
    "Wk": (0.03121, 0.04931, 0.07756, 0.1207, 0.1832, 0.2644, 0.3504, 0.4188, 0.4588, 0.4767, 0.4825, 0.4846,
           0.4935, 0.5308, 0.6335, 0.8071, 0.9648, 1.039, 1.054, 1.037, 0.9884, 0.8989, 0.7743, 0.6373, 0.5103,
           0.4031, 0.316, 0.2451, 0.1857, 0.1339, 0.08873),
    "Wd": (0.06242, 0.09867, 0.1553, 0.242, 0.3682, 0.533, 0.7097, 0.854, 0.9443, 0.9914, 1.011, 1.007, 0.9707,
           0.8913, 0.7733, 0.6398, 0.5143, 0.4081, 0.3226, 0.255, 0.2017, 0.1597, 0.1266, 0.1004, 0.07958,
           0.06299, 0.04965, 0.03872, 0.02946, 0.0213, 0.01414),
    "Wc": (0.06238, 0.09858, 0.1551, 0.2415, 0.3669, 0.5302, 0.7042, 0.8442, 0.9292, 0.9716, 0.991, 1.0, 1.006,
           1.012, 1.017, 1.023, 1.024, 1.013, 0.9739, 0.8941, 0.7762, 0.6425, 0.5166, 0.4098, 0.3236, 0.2549,
           0.2002, 0.1557, 0.1182, 0.08538, 0.05665),
}
#: ISO 8041-1 Table 1: factors at the reference frequency 100 rad/s (ZETLAB; jmrplens/phonometry)
ISO8041_REFERENCE = {"Wc": 0.5145, "Wd": 0.1261}


@case("post.weighting.iso8041", AREA, "Wk, Wd, Wc against ISO 8041-1 Annex B and its reference-frequency factors")
def weighting_iso8041() -> list[Check]:
    """|W| at the 31 exact band centres 0.1-100 Hz of ISO 8041-1:2017 Annex B (the design goals the
    standard derives from the filter definitions), tolerance half a unit in the table's fourth
    digit, and Wc, Wd at 100 rad/s against Table 1 (four digits). raildyn's Wb is EN 12299's, not
    ISO 8041's (other Q4, Q5, Q6: the curves differ by -8 to +13 %): its Annex B table does not apply."""
    out = []
    src = "ISO 8041-1:2017 Annex B as transcribed in jmrplens/phonometry (reference README; SRC x 2 with the filter)"
    for name, table in ISO8041_TABLES.items():
        w = post.weighting(name)
        for n, ref in zip(range(-10, 21), table):
            out.append(Check(f"post.weighting.iso8041.{name}.n={n}", AREA, f"|{name}| at 10^({n}/10) = "
                             f"{10 ** (n / 10):.4g} Hz", ref, float(w.magnitude(10 ** (n / 10))), half_unit(ref, 4),
                             src + "; half a unit in the 4th digit", kind="independent"))
    for name, ref in ISO8041_REFERENCE.items():
        out.append(Check(f"post.weighting.iso8041.{name}.100rad_s", AREA, f"|{name}| at 100 rad/s (15.915 Hz)", ref,
                         float(post.weighting(name).magnitude(100 / (2 * math.pi))), half_unit(ref, 4),
                         "ISO 8041-1 Table 1 (ZETLAB; jmrplens/phonometry; reference README)", kind="independent"))
    return out


#: ISO 2631-1:1997 Table 3, factors x 1000 at the nominal 1/3-octave frequencies, three significant
#: digits, as transcribed in two public programs (reference README): Wk 0.5-80 Hz, Wd 1-80 Hz
ISO2631_TABLES = {
    "Wk": (-33, (418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054, 1036, 988, 902, 768, 636, 513, 405,
                 314, 246, 186, 132)),
    "Wd": (-30, (1011, 1008, 968, 890, 776, 642, 512, 409, 323, 253, 212, 161, 125, 100, 80.0, 63.2, 49.4, 38.8,
                 29.5, 21.1)),
}
ISO2631_WD_10HZ = ("both public transcriptions of ISO 2631-1:1997 Table 3 read 212 at 10 Hz; the standard's own "
                   "filter and ISO 8041-1 Annex B give 0.2017 (post.weighting.iso8041.Wd.n=10 passes): probably a "
                   "misprint in the 1997 table (reference README)")


@case("post.weighting.iso2631", AREA, "Wk and Wd against ISO 2631-1 Table 3")
def weighting_iso2631() -> list[Check]:
    """|W| at the nominal 1/3-octave frequencies of ISO 2631-1:1997 Table 3 (three digits).
    Tolerance one unit in the third digit: at the nominal frequencies (not the exact band centres
    of ISO 8041) the printed factors do not all round from the filter (Wk at 16 Hz: 0.7687, printed
    768). Wd at 10 Hz is a known gap: the table's 212 against the filter's 0.2017."""
    out = []
    for name, (first, table) in ISO2631_TABLES.items():
        w = post.weighting(name)
        for x, factor in enumerate(table, start=first):
            f, ref = octave.nominal_frequency(x), factor / 1000
            out.append(Check(f"post.weighting.iso2631.{name}.{f:g}Hz", AREA, f"|{name}| at {f:g} Hz (nominal)", ref,
                             float(w.magnitude(f)), 2 * half_unit(ref, 3), "ISO 2631-1:1997 Table 3 as transcribed in "
                             "two public programs (reference README); one unit in the 3rd digit", kind="independent",
                             known_gap=ISO2631_WD_10HZ if (name, f) == ("Wd", 10.0) else ""))
    return out


@case("post.weighting.digital", AREA, "frequency-domain realisation of the weightings against the analogue filter")
def weighting_digital() -> list[Check]:
    fs = 200.0
    t = np.arange(int(50 * fs)) / fs
    steady = (t >= 20.0) & (t < 45.0)  # after the 17 s settling time, before the end
    out = []
    for name, w in post.WEIGHTINGS.items():
        for f in (0.3, 1.0, 4.0, 17.3, 50.0, 90.0):  # 90 Hz = 0.45 fs
            y = post.apply_weighting(np.sin(2 * np.pi * f * t), name, fs)
            h = post.fit_sinusoid(t[steady], y[steady], f)
            reference = complex(w.response(f))
            out.append(Check(f"post.weighting.digital.{name}.{f:g}Hz", AREA, f"|H_digital - H| / |H|, {name}, "
                             f"{f:g} Hz at fs = {fs:g} Hz", 0.0, abs(h - reference) / abs(reference), 1e-6,
                             "analogue H(j 2 pi f) (steady-state gain and phase of a sinusoid); 1e-6: exact at the "
                             "bins, the rest is the settling and the fit", kind="consistency"))
    return out


# --- spectra ------------------------------------------------------------------------------------------------

@case("post.psd.sinusoids", AREA, "Welch density and FFT amplitudes of known sinusoids")
def psd_sinusoids() -> list[Check]:
    fs, n = 256.0, 2**16
    t = np.arange(n) / fs
    parts = ((3.0, 0.7), (12.5, 0.2), (40.0, 1.3))  # (Hz, amplitude); on bins of an 8 s segment
    x = sum(a * np.sin(2 * np.pi * f * t + f) for f, a in parts)
    density = post.psd(x, fs, segment=8.0)
    amplitude = post.amplitude_spectrum(x, fs)
    out = []
    for f, a in parts:
        band = density.band_power(f - 5 * density.resolution, f + 5 * density.resolution)
        out.append(Check(f"post.psd.sinusoid.{f:g}Hz", AREA, f"mean square in {f:g} Hz +- 5 bins (Welch, Hann)",
                         a**2 / 2, band, 1e-6, "a^2 / 2 of a sinusoid; Hann leakage beyond 5 bins < 1e-6",
                         unit="(m/s^2)^2", relative=True, kind="independent"))
        k = int(round(f / amplitude.resolution))
        out.append(Check(f"post.amplitude.sinusoid.{f:g}Hz", AREA, f"FFT amplitude at {f:g} Hz", a,
                         float(amplitude.values[k]), 1e-9, "amplitude of a sinusoid on a bin; round-off only",
                         unit="m/s^2", relative=True, kind="independent"))
    return out


@case("post.psd.white_noise", AREA, "Welch density of white noise: level and Parseval")
def psd_white_noise() -> list[Check]:
    fs, n, sigma = 200.0, 2**18, 0.3
    x = np.random.default_rng(12299).normal(0.0, sigma, n)
    density = post.psd(x, fs, segment=5.12)
    interior = (density.frequency > 1.0) & (density.frequency < fs / 2 - 1.0)
    return [
        Check("post.psd.white_noise.parseval", AREA, "integral of the density / variance", 1.0,
              density.band_power(0.0, fs / 2) / float(np.var(x)), 5e-3,
              "Parseval; 5e-3: the Hann-weighted segments' variance against the record's (N = 2^18)", relative=True,
              kind="consistency"),
        Check("post.psd.white_noise.level", AREA, "mean density / (2 sigma^2 / fs)", 1.0,
              float(np.mean(density.values[interior])) / (2 * sigma**2 / fs), 1e-2,
              "one-sided density of white noise 2 sigma^2 / fs; 1e-2: 4 standard errors of the mean", relative=True,
              kind="independent"),
    ]


@case("post.octave.sinusoid", AREA, "1/3-octave band levels of a sinusoid")
def octave_sinusoid() -> list[Check]:
    fs, amplitude = 256.0, 0.4
    t = np.arange(int(120 * fs)) / fs
    bands = post.third_octave_bands(amplitude * np.sin(2 * np.pi * 10.0 * t), fs, fmin=1.0, fmax=80.0)
    k = int(np.flatnonzero(bands.nominal == 10.0)[0])
    others = np.delete(bands.rms, k)
    return [
        Check("post.octave.sinusoid.band", AREA, "r.m.s. in the 10 Hz band", amplitude / math.sqrt(2),
              float(bands.rms[k]), 1e-6, "a / sqrt(2) of a sinusoid in its band; Hann leakage beyond the band edges",
              unit="m/s^2", relative=True, kind="independent"),
        Check("post.octave.sinusoid.others", AREA, "largest r.m.s. in any other band / a", 0.0,
              float(others.max()) / amplitude, 1e-3, "no power outside the sinusoid's band (Hann side lobes)",
              kind="independent"),
        Check("post.octave.centres", AREA, "largest |nominal / exact - 1| of the mid-band frequencies 1-80 Hz, at "
              "most 2.5 %", 0.025, float(np.max(np.abs(bands.nominal / bands.exact - 1))), 0.0,
              "IEC 61260-1: nominal frequencies within about 2 % of the exact base-ten ones", kind="inequality",
              bound="upper"),
    ]


# --- stability ----------------------------------------------------------------------------------------------

def _burst(half_cycles: int, fs: float = 500.0, f: float = 5.0, inside: float = 10.0, outside: float = 3.0):
    t = np.arange(int(20 * fs)) / fs
    amplitude = np.where((t >= 5.0) & (t < 5.0 + half_cycles / (2 * f)), inside, outside)
    return amplitude * np.sin(2 * np.pi * f * (t - 5.0)), fs


@case("post.stability.frame", AREA, "GB/T 5599 bogie-frame criterion on synthetic stable and unstable signals")
def frame_criterion() -> list[Check]:
    out = []
    for n in (5, 6, 12):
        x, fs = _burst(n)
        r = post.frame_lateral_stability(x, fs)
        out.append(Check(f"post.stability.frame.burst{n}", AREA, f"longest run of peaks >= 8 m/s^2, a 5 Hz burst of "
                         f"{n} half cycles at 10 m/s^2 in 3 m/s^2", float(n), float(r.longest_run), 0.0,
                         "construction: the burst's half cycles; unstable from 6 (GB/T 5599)", kind="independent"))
    rng = np.random.default_rng(5599)
    fs = 500.0
    t = np.arange(int(30 * fs)) / fs
    noise = post.band_pass(rng.normal(0, 2.0, t.size), 0.5, 10.0, fs)
    hunting = np.where(t > 10, 9.0, 0.0) * np.sin(2 * np.pi * 6.5 * t)  # limit cycle from 10 s
    unstable = post.frame_lateral_stability(noise + hunting, fs)
    stable = post.frame_lateral_stability(noise, fs)
    out.append(Check("post.stability.frame.hunting", AREA, "flagged: 9 m/s^2 limit cycle at 6.5 Hz in noise", 0.0,
                     float(unstable.stable), 0.0, "construction: 260 half cycles above the limit", kind="independent"))
    out.append(Check("post.stability.frame.noise", AREA, "passed: 0.5-10 Hz noise, r.m.s. about 1.4 m/s^2", 1.0,
                     float(stable.stable), 0.0, "construction: 8 m/s^2 is more than 5 r.m.s.", kind="independent"))
    return out


@case("post.stability.sum_y", AREA, "EN 14363 sum-Y r.m.s. on synthetic stable and unstable signals")
def sum_y_criterion() -> list[Check]:
    fs, speed, axle = 500.0, 50.0, 140e3
    t = np.arange(int(12 * fs)) / fs  # 600 m
    limit = (10e3 + axle / 3) / 2
    out = []
    for amplitude, label in ((50e3, "unstable"), (20e3, "stable")):
        x = amplitude * np.sin(2 * np.pi * 6.0 * t) + 5e3  # a mean (curving) force is filtered out
        r = post.sum_y_instability(x, axle, fs, speed)
        out.append(Check(f"post.stability.sum_y.{label}.rms", AREA, f"largest 100 m r.m.s., 6 Hz, amplitude "
                         f"{amplitude / 1e3:g} kN", amplitude / math.sqrt(2), r.value, 1e-2,
                         "a / sqrt(2); 1e-2: the band-pass's gain at f0 and its end effects", unit="N", relative=True,
                         kind="independent"))
        out.append(Check(f"post.stability.sum_y.{label}.limit", AREA, "limit (10 kN + P0/3)/2, P0 = 140 kN", limit,
                         r.limit, 1e-12, "EN 14363 (as cited; unconfirmed): the formula the implementation "
                         "evaluates", unit="N", relative=True, kind="consistency"))
        out.append(Check(f"post.stability.sum_y.{label}.verdict", AREA, f"{label}: stable = 1",
                         float(label == "stable"), float(r.stable), 0.0, f"construction: r.m.s. {amplitude / math.sqrt(2) / 1e3:.1f} kN against "
                         f"{limit / 1e3:.1f} kN", kind="independent"))
    return out


# --- statistics and limits -----------------------------------------------------------------------------------

@case("post.statistics.percentiles", AREA, "percentiles and sliding means on known distributions")
def percentiles() -> list[Check]:
    from scipy.stats import norm

    n = 200001
    normal = norm.ppf((np.arange(n) + 0.5) / n)  # the standard normal's quantiles, evenly in probability
    uniform = np.arange(1001.0)
    out = [Check(f"post.statistics.normal.{q:g}", AREA, f"{q:g}th percentile of N(0, 1)", float(norm.ppf(q / 100)),
                 post.percentile(normal, q), 1e-3, "scipy.stats.norm.ppf; 1e-3: the quantile grid's spacing",
                 relative=True, kind="independent") for q in (0.15, 5.0, 95.0, 99.85)]
    out += [Check(f"post.statistics.uniform.{q:g}", AREA, f"{q:g}th percentile of 0, 1, ..., 1000", q * 10,
                  post.percentile(uniform, q), 1e-9, "linear interpolation between order statistics: q (n-1)/100",
                  kind="independent")
            for q in (5.0, 95.0, 99.85)]
    d = np.arange(0.0, 100.0, 0.01)
    _, wave = post.sliding_mean(np.sin(2 * np.pi * d / 2.0), d, 2.0)
    centres, ramp = post.sliding_mean(3.0 * d, d, 2.0)
    out.append(Check("post.statistics.sliding_wave", AREA, "largest |2 m mean| of a sine of 2 m wavelength", 0.0,
                     float(np.max(np.abs(wave))), 1e-9, "a whole wavelength averages to 0", kind="independent"))
    out.append(Check("post.statistics.sliding_ramp", AREA, "largest |2 m mean - ramp at the centre| (ramp 3 d)", 0.0,
                     float(np.max(np.abs(ramp - 3.0 * (centres - 0.005)))), 1e-9,
                     "mean of a ramp over [c - 1, c + 1) sampled every 0.01 m: its value at c - 0.005",
                     kind="independent"))
    return out


@case("post.safety.limits", AREA, "Nadal and Prud'homme limits, Y/Q and dQ/Q0 of constant forces")
def safety_limits() -> list[Check]:
    fs, speed = 500.0, 50.0
    n = int(2 * fs)
    q, y = np.full(n, 70e3), np.full(n, -28e3)  # left wheel pushed outwards (-y)
    return [
        Check("post.safety.nadal", AREA, "Nadal, 70 deg, mu 0.3", (math.tan(math.radians(70)) - 0.3) /
              (1 + 0.3 * math.tan(math.radians(70))), post.nadal_limit(math.radians(70), 0.3), 1e-12,
              "(tan g - mu) / (1 + mu tan g): the formula the implementation evaluates", relative=True,
              kind="consistency"),
        Check("post.safety.prudhomme", AREA, "Prud'homme, P0 = 140 kN, alpha 1", 56666.666666666664,
              post.prudhomme_limit(140e3), 1e-12, "10 kN + P0/3: the formula the implementation evaluates", unit="N",
              relative=True, kind="consistency"),
        Check("post.safety.derailment_constant", AREA, "Y/Q of a left wheel, Y = -28 kN, Q = 70 kN (EN 14363)", 0.4,
              post.assess_derailment(y, q, "left", fs, speed).value, 1e-9,
              "constant forces pass the filter and the 2 m mean unchanged", relative=True, kind="independent"),
        Check("post.safety.unloading_constant", AREA, "dQ/Q0 of Q = 70 kN, Q0 = 80 kN (EN 14363)", 0.125,
              post.assess_unloading(q, 80e3, fs, speed).value, 1e-9, "(Q0 - Q)/Q0 of constant forces", relative=True,
              kind="independent"),
    ]
