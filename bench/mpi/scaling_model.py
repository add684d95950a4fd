#!/usr/bin/env python3
"""Parallel efficiency of sph_sim's slab decomposition (solver/Slabs.h) on 1 to 64 nodes,
modelled from costs measured on one machine (docs/parallel.md, "Scaling").

A cubic block of N fluid particles at spacing d, cells of h = 2 d: L = N^(1/3) / 2 layers
across the slab axis, each of 2 N^(2/3) particles. P processes (one a node) hold N / P
particles each and, but for the two ends, a halo of one layer on either side.

Per sub-step and process:
  compute  T_c = (N / P) / R, R the measured particle-steps per second of one process;
  halo     2 sides x (messages x latency + bytes per halo particle x 2 N^(2/3) / bandwidth),
           sent and received at once (full duplex);
  global   reductions x ceil(log2 P) x latency (the histogram, the maxima, the checks).
  overhead OVERHEAD x T_c on P >= 2: what the decomposition costs on one machine, where the
           messages are nearly free (the sort and hand-over of particles, the imbalance of
           whole layers): measured as 2 processes x 1 thread against 1 process x 2 threads.
Efficiency E = T_c / (T_c (1 + overhead) + halo + global). The slabs cannot be thinner than a
layer (P <= L): beyond, "-".

  scaling_model.py [R=5.2e6] [OVERHEAD=0.11] [LATENCY=20e-6] [BANDWIDTH=1.25e9]
                   [SOLVER=wcsph|dfsph] [ITERATIONS=9]
"""
import math
import sys

args = dict(a.split("=", 1) for a in sys.argv[1:])
rate = float(args.get("R", 5.2e6))            # particle-steps/s of one process (measured)
latency = float(args.get("LATENCY", 20e-6))   # s per message, 10 Gb/s Ethernet (TCP)
bandwidth = float(args.get("BANDWIDTH", 1.25e9))  # bytes/s, 10 Gb/s
solver = args.get("SOLVER", "wcsph")
overhead = float(args.get("OVERHEAD", 0.11))  # measured, docs/parallel.md
iterations = float(args.get("ITERATIONS", 9.0))  # DFSPH: pressure + divergence iterations

# What crosses a slab boundary per halo particle and sub-step (bytes), and the messages per
# side (each exchange is a count and a payload):
#   distribute: x, v (12 + 12), id (4), the carried fields (WCSPH summation: none);
#   refreshes: rho (4), v (12), the surface tension's normal n (12).
if solver == "wcsph":
    per_particle = 28 + 4 + 12 + 12
    messages = 2 * (2 + 3)
    reductions = 4
else:
    # DFSPH: 2 carried fields (8 more in the halo), rho, v; per iteration y (4) and moves (12).
    per_particle = 36 + 4 + 12 + 12 + iterations * 16
    messages = 2 * (2 + 3 + 2 * iterations)
    reductions = 4 + iterations * 3

print(f"solver {solver}: R = {rate:.3g} particle-steps/s a process, overhead {overhead:.2f}, latency {latency * 1e6:.0f} us, "
      f"bandwidth {bandwidth / 1e9:.2f} GB/s, {per_particle:.0f} bytes per halo particle, "
      f"{messages:.0f} messages per side, {reductions:.0f} reductions a sub-step")
nodes = [1, 2, 4, 8, 16, 32, 64]
print("| particles | layers | " + " | ".join(f"P = {p}" for p in nodes) + " |")
print("|---|---|" + "---|" * len(nodes))
for n in (1e6, 1e7, 1e8):
    layers = n ** (1 / 3) / 2
    halo = 2 * n ** (2 / 3)  # particles in one layer
    row = []
    for p in nodes:
        if p > layers:
            row.append("-")
            continue
        compute = n / p / rate
        sides = 0 if p == 1 else 1  # both sides exchange at once: one side's time
        comm = sides * (messages / 2 * latency + per_particle * halo / bandwidth)
        glob = reductions * math.ceil(math.log2(p)) * latency if p > 1 else 0.0
        extra = overhead * compute if p > 1 else 0.0
        eff = compute / (compute + extra + comm + glob)
        row.append(f"{eff:.2f} ({compute * 1e3:.3g} ms)")
    print(f"| {n:.0e} | {layers:.0f} | " + " | ".join(row) + " |")
