#!/usr/bin/python3
"""Linear wavemaker theory's own record through validate_wavemaker's measure.

The piston of solver/validation/Wavemaker.h starts at full speed, X(t) = (S/2) sin(omega t)
from t = 0. Linear potential flow answers each frequency sigma of that start with its
progressive wave, i (H/S)(sigma) X^(sigma) exp(-i k(sigma) x) (Biesel's transfer function,
the elevation in phase with the paddle's velocity; omega^2 = g k tanh(k h)), plus evanescent
modes that are gone at the gauges (2, 3 and 4 h). The far wall reflects the whole train
(an image at 2 L - x). The elevation is averaged by the gauges' cos^2 window (F(k a)) and
measured as measureWavemaker does: the window [x / c_g + T, (2 L - x) / c_g - T], the first
harmonic by least squares (with a linear trend) and the mean crest-to-trough height of the
full waves, both divided by F(k_omega a). What it prints is the measure's own error on an
exact linear wave: how close to Biesel a perfect solver could read.

  /usr/bin/python3 bench/solver/linear_wavemaker.py [H/D=15] [RAMP_PERIODS=0]
RAMP_PERIODS > 0: the paddle's amplitude rises over that many periods as (1 - cos(pi t /
ramp)) / 2, the windows open the ramp's time later and the flume is longer by half the
ramp's run at c_g (as validate_wavemaker's RAMP_PERIODS).
(needs Debian's python3-numpy; the system python, not a pyenv one.)
"""
import sys

import numpy as np

G, DEPTH = 9.81, 0.2


def wavenumber(w):
    w = np.atleast_1d(np.abs(w)).astype(float)
    k = np.maximum(w * w / G, 1e-12)
    k = k / np.tanh(np.power(k * DEPTH, 0.75)) ** (2.0 / 3.0)
    for _ in range(60):  # Newton on g k tanh(k h) = w^2
        t = np.tanh(k * DEPTH)
        k -= (G * k * t - w * w) / (G * t + G * k * DEPTH * (1.0 - t * t))
    return k


def biesel(kh):
    kh = np.minimum(kh, 30.0)
    return 2.0 * (np.cosh(2.0 * kh) - 1.0) / (np.sinh(2.0 * kh) + 2.0 * kh)


def window_response(ka):
    return np.sinc(ka / np.pi) * np.pi ** 2 / (np.pi ** 2 - ka ** 2)


def measure(kh, per_depth, reflect, ramp_periods=0.0):
    h = DEPTH
    k = kh / h
    w = np.sqrt(G * k * np.tanh(kh))
    T = 2.0 * np.pi / w
    cg = 0.5 * w / k * (1.0 + 2.0 * kh / np.sinh(2.0 * kh))
    d = h / per_depth
    ramp = ramp_periods * T
    # wavemakerScene's flume (longer by half the ramp's run, so the last gauge keeps 3 T)
    L = np.ceil((4.0 * h + (2.5 * T + 0.5 * ramp) * cg) / d - 1e-6) * d
    amplitude = 0.5 * 0.1 * h / biesel(kh)  # H = 0.1 h
    dt, span = 0.01, 400.0  # frames of 1/100 s; a long span so nothing wraps around
    t = np.arange(int(span / dt)) * dt
    end = (2.0 * L - 2.0 * h) / cg - T
    X = amplitude * np.sin(w * t)
    if ramp > 0.0:  # the amplitude rises as (1 - cos(pi t / ramp)) / 2
        X *= np.where(t < ramp, 0.5 * (1.0 - np.cos(np.pi * t / ramp)), 1.0)
    X[t > end + 20.0] = 0.0  # stops long after the last window closes
    spectrum = np.fft.rfft(X)
    sigma = 2.0 * np.pi * np.fft.rfftfreq(t.size, dt)
    ks = wavenumber(sigma)
    transfer = biesel(ks * h)
    transfer[0] = 0.0
    a = 0.25 * h
    rows = []
    for x in (2.0 * h, 3.0 * h, 4.0 * h):
        travel = np.exp(-1j * ks * x)
        if reflect:
            travel = travel + np.exp(-1j * ks * (2.0 * L - x))
        eta = np.fft.irfft(1j * transfer * spectrum * travel * window_response(ks * a), t.size)
        lo, hi = x / cg + T + ramp, min((2.0 * L - x) / cg - T, end)
        m = (t >= lo) & (t <= hi)
        tt, ee = t[m], eta[m]
        tm = 0.5 * (tt[0] + tt[-1])
        A = np.stack([np.ones_like(tt), tt - tm, np.cos(w * tt), np.sin(w * tt)], 1)
        c = np.linalg.lstsq(A, ee, rcond=None)[0]
        fw = window_response(k * a)
        fit = 2.0 * np.hypot(c[2], c[3]) / fw
        e = ee - c[0] - c[1] * (tt - tm)
        up = [i for i in range(1, e.size) if e[i - 1] < 0.0 <= e[i]]
        heights = [(e[up[j]:up[j + 1]].max() - e[up[j]:up[j + 1]].min()) / fw
                   for j in range(len(up) - 1)]
        mean = np.mean(heights) if heights else float("nan")
        rows.append((x / h, fit / (0.1 * h), mean / (0.1 * h), len(heights), lo, hi))
    return rows


def main():
    per_depth = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    ramp_periods = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
    print("| k h | far wall | gauge | window | full waves | first harmonic / Biesel | "
          "mean height / Biesel |\n|---|---|---|---|---|---|---|")
    for kh in (1.5, 0.8):
        for reflect in (False, True):
            for x, fit, mean, n, lo, hi in measure(kh, per_depth, reflect, ramp_periods):
                print(f"| {kh} | {'reflects' if reflect else 'absorbs'} | {x:.0f} h | "
                      f"{lo:.2f}-{hi:.2f} s | {n} | {fit:.3f} | {mean:.3f} |")


if __name__ == "__main__":
    main()
