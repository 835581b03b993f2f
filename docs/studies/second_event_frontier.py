#!/usr/bin/env python3
"""How short can the second event's full-to-zero phase window be under the valve limits?

A design study behind docs/events.md ("What the limits require of the window"), not part of
the product: numpy and scipy, run by hand (python3 docs/studies/second_event_frontier.py).

Model (the additive model the exhaust profile was designed in, docs/events.md): near the
second event the valve lift is y = V * T(u1(theta) - e(theta + phi)), u1 = T^-1(f1/V) the
cam's normalised lift (f1 the second event's valve lift with the eccentric at maximum), e the
eccentric's normalised cut (e = 1 - u2), T the seating ramp of crates/synthesis/src/transfer.rs.
The phase phi moves the eccentric's cut across the second event's rise; the window runs from
the last phase where the event is full (within TOL) to the first where it is zero (within TOL).

For each second-event rise (the shortest polynomial flank s'' = u^4 Q(u), Q of degree 8,
within an opening acceleration, a top deceleration and a jerk bound: a linear program, as for
the profile) the script builds the FASTEST cut: e advanced one step at a time by the largest
increment for which the valve acceleration stays >= acc_min at EVERY phase at once (and the
jerk >= -jerk_max), with e' capped at c. acc_max is then evaluated at every phase and a cut that
exceeds it is discarded; jerk <= +jerk_max is NOT enforced (the cut's corners would need
smoothing, which only lengthens it), so the windows are optimistic: a floor for each rise.
"""
import itertools
import sys

import numpy as np
from scipy.optimize import linprog

V = 8.0          # valve lift at full cam and eccentric lift, mm
TOL = 0.001      # "full" and "zero" within 1 um, as `hvvt windows`
H_DEG = 0.25     # angle step of the model, deg
SECOND = 2.0     # second event's lift, mm


class Ramp:
    """The seating ramp T(u) (Transfer::SeatingRamp) with ramp share ur."""

    def __init__(self, ur):
        self.ur, self.m = ur, 1.0 / (1.0 - 0.4 * ur)
        self.ug = np.linspace(0.0, 1.0, 200001)
        self.tg = self.t(self.ug)

    def t(self, u):
        u = np.clip(u, 0.0, 1.0)
        x = np.minimum(u / self.ur, 1.0)
        ramp = self.m * self.ur * (2 * x**3 - 2 * x**4 + 0.6 * x**5)
        return np.where(u < self.ur, ramp, self.m * self.ur * 0.6 + self.m * (u - self.ur))

    def inv(self, t):
        return np.interp(t, self.tg, self.ug)


def rise(amax, amin, jmax, n=8, points=801):
    """Shortest polynomial rise to SECOND mm within the bounds; its valve lift at H_DEG steps."""
    u = np.linspace(0.0, 1.0, points)
    acc = np.array([[x ** (4 + k) for k in range(n + 1)] for x in u])
    jerk = np.array([[(4 + k) * x ** (3 + k) for k in range(n + 1)] for x in u])
    vel = np.array([[x ** (5 + k) / (5 + k) for k in range(n + 1)] for x in u])
    a_eq = [[1 / (5 + k) for k in range(n + 1)], [1 / ((5 + k) * (6 + k)) for k in range(n + 1)],
            [1.0] * (n + 1)]          # velocity 0 and lift 1 at the top, acceleration 0 there
    b_eq = [0.0, 1.0, 0.0]

    def feasible(beta):
        d = SECOND
        a_ub = np.vstack([acc * d / beta**2, -acc * d / beta**2, jerk * d / beta**3,
                          -jerk * d / beta**3, -vel])
        b_ub = np.concatenate([np.full(points, amax), np.full(points, -amin),
                               np.full(points, jmax), np.full(points, jmax),
                               -0.05 * u**5 * (1 - u)])
        r = linprog(np.zeros(n + 1), A_ub=a_ub, b_ub=b_ub, A_eq=np.array(a_eq),
                    b_eq=np.array(b_eq), bounds=[(None, None)] * (n + 1), method="highs")
        return r.x if r.status == 0 else None

    lo, hi = 0.3, 3.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if feasible(mid) is None else (lo, mid)
    q = feasible(hi)
    steps = int(round(np.degrees(hi) / H_DEG))
    s = np.linspace(0.0, 1.0, steps + 1)
    lift = sum(c * s ** (6 + k) / ((5 + k) * (6 + k)) for k, c in enumerate(q))
    return np.degrees(hi), SECOND * lift


def fastest_cut(ramp, f1, acc_min, jmax, cap):
    h = np.radians(H_DEG)
    u1r = ramp.inv(f1 / V)
    a, nr = u1r[-1], len(u1r) - 1
    sig = np.arange(-160, nr + 3)    # cam step at which the cut starts, one per phase

    def u1(i):
        return np.where(i < 0, 0.0, np.where(i > nr, a, u1r[np.clip(i, 0, nr)]))

    e = [0.0, 0.0, 0.0, 0.0]
    while e[-1] < a + 0.06:
        j = len(e) - 3
        y1, y2, y3 = (V * ramp.t(np.maximum(u1(sig + j - k) - e[-k], 0.0)) for k in (1, 2, 3))
        lo = np.maximum(2 * y1 - y2 + acc_min * h * h, 3 * y1 - 3 * y2 + y3 - jmax * h**3)
        lifted = (y1 > 1e-12) | (y2 > 1e-12)
        ub = np.where((lo > 0) & lifted, u1(sig + j) - ramp.inv(np.clip(lo / V, 0, 1)), np.inf)
        e.append(max(min(ub.min(), e[-1] + cap * h), e[-1]))
        if len(e) > 4000:
            raise RuntimeError("cut does not finish")
    return np.array(e[3:]), a, nr


def sweep(ramp, f1, e):
    """Window width (deg), the largest valve acceleration and |jerk| over all phases."""
    h = np.radians(H_DEG)
    u1r = ramp.inv(f1 / V)
    a, nr, ne = u1r[-1], len(u1r) - 1, len(e)
    i = np.arange(-ne - 10, nr + ne + 10)
    u = np.where(i < 0, 0.0, np.where(i > nr, a, u1r[np.clip(i, 0, nr)]))
    full, zero, acc_max, jerk = None, None, 0.0, 0.0
    for s in range(-ne - 5, nr + ne):
        k = i - s
        ev = np.where(k < 0, 0.0, np.where(k >= ne, 10.0, e[np.clip(k, 0, ne - 1)]))
        y = V * ramp.t(np.maximum(u - ev, 0.0))
        top = y.max()
        if top >= SECOND - TOL and full is None:
            full = s
        if top <= TOL:
            zero = s
        lifted = y[1:-1] > 1e-9
        if lifted.any():
            acc_max = max(acc_max, ((y[2:] - 2 * y[1:-1] + y[:-2]) / h**2)[lifted].max())
        near = (y[1:-2] > 1e-9) | (y[2:-1] > 1e-9)
        if near.any():
            third = (y[3:] - 3 * y[2:-1] + 3 * y[1:-2] - y[:-3]) / h**3
            jerk = max(jerk, np.abs(third[near]).max())
    return (full - zero) * H_DEG, acc_max, jerk


def main():
    acc_mins = [float(x) for x in (sys.argv[1] if len(sys.argv) > 1 else "-26,-33,-40").split(",")]
    ramps = [float(x) for x in (sys.argv[2] if len(sys.argv) > 2 else "0.1,0.2,0.3,0.9").split(",")]
    rises = {(am, top): rise(am, top, 900.0) for am, top in
             itertools.product([40.0, 66.0], [-8.0, -11.0, -14.0, -17.0, -20.0])}
    print("acc_min  ramp  best window  rise (acc_max, top, duration)  cut cap  acc_max  |jerk|")
    for acc_min, ur in itertools.product(acc_mins, ramps):
        ramp, best = Ramp(ur), None
        for (am, top), (dur, f1) in rises.items():
            if top < acc_min:
                continue
            for cap in (0.5, 0.7, 1.0, 1.5):
                e, _, _ = fastest_cut(ramp, f1, acc_min, 1000.0, cap)
                width, amax, jerk = sweep(ramp, f1, e)
                if amax <= 70.0 and (best is None or width < best[0]):
                    best = (width, am, top, dur, cap, amax, jerk)
        if best is None:
            print(f"{acc_min:7.0f}  {ur:4.2f}  none within acc_max 70")
        else:
            w, am, top, dur, cap, amax, jerk = best
            print(f"{acc_min:7.0f}  {ur:4.2f}  {w:8.2f} deg  ({am:.0f}, {top:.0f}, {dur:.1f} deg)"
                  f"        {cap:.1f}     {amax:.1f}  {jerk:8.0f}", flush=True)


if __name__ == "__main__":
    main()
