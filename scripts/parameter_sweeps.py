#!/usr/bin/python3
"""Regenerates docs/parameters.md and docs/images/sweep_*.png end to end.

Runs sph_sim on the example scenes with one parameter changed at a time (`--set`), surfaces
the frames with sph_surface, measures the effect from the meshes (PLY) and the per-frame
statistics (stats.jsonl), renders one frame of every run with sph_render and joins them side by
side with ImageMagick's `convert`. Only the Python standard library is used.

    bash scripts/parameter_sweeps.sh             # everything, 2.5 to 5 minutes on 2 cores
    bash scripts/parameter_sweeps.sh --keep      # keep the work directory in /tmp
    bash scripts/parameter_sweeps.sh --only viscosity,spacing --keep   # some, no page
    bash scripts/parameter_sweeps.sh --doc-only /tmp/sph_sweeps_x/results.json

Tools are looked up in $SPH_SIM / $SPH_SURFACE / $SPH_RENDER, else in build/, build-lead/,
build-surfacing/, build-render/ of the repository. Everything but docs/parameters.md and
docs/images/sweep_*.png is written into a temporary directory under /tmp.
"""

import argparse
import json
import math
import os
import platform
import shutil
import struct
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(REPO, "docs", "parameters.md")
IMAGES = os.path.join(REPO, "docs", "images")

DAM = "scenes/dam_break.json"
CUBE = "scenes/cube_to_sphere.json"
DAM_WIDTH = 0.146          # a: width of the dam-break column (m), from scenes/dam_break.json
DAM_FRAMES = 24            # 0.4 s at 60 fps
DAM_FRONT_FRAMES = (6, 12)  # t = 0.1 s and 0.2 s: before the front reaches the far wall (4a)
DAM_RENDER_FRAME = 24
CUBE_FRAMES = 60           # 0.25 s at 240 fps: the cube rounds within a few hundredths of a second
CUBE_FPS = 240.0
CUBE_RENDER_FRAME = 6      # 0.025 s
CUBE_PROBES = (3, 6, 12, 24, 60)
ROUND_RATIO = 1.05         # "round": farthest vertex within 1.05 R of the equal-volume sphere
FPS = 60.0
IMAGE_SIZE = "320x240"
MAX_IMAGE_BYTES = 150 * 1024

DAM_CAMERA = ["--eye", "0.60,0.55,0.95", "--target", "0.30,0.10,0.073"]
CUBE_CAMERA = ["--eye", "0.22,0.16,0.26", "--target", "0,0,0"]

DAM_BASE = ["particles.spacing=0.0146"]
CUBE_BASE = ["particles.spacing=0.01", "time.fps=240"]

SWEEPS = [
    {"key": "viscosity", "title": "Viscosity `fluid.viscosity`", "scene": DAM, "kind": "dam",
     "path": "fluid.viscosity", "values": [0.01, 10, 100], "unit": "Pa s", "base": DAM_BASE},
    {"key": "surface_tension", "title": "Surface tension `fluid.surfaceTension.coefficient`",
     "scene": CUBE, "kind": "cube", "path": "fluid.surfaceTension.coefficient",
     "values": [0.5, 2, 8], "unit": "", "base": CUBE_BASE},
    {"key": "speed_of_sound", "title": "Speed of sound `fluid.speedOfSound`", "scene": DAM,
     "kind": "dam", "path": "fluid.speedOfSound", "values": [10, 30, 60], "unit": "m/s",
     "base": DAM_BASE},
    {"key": "spacing", "title": "Particle spacing `particles.spacing`", "scene": DAM,
     "kind": "dam", "path": "particles.spacing", "values": [0.0146, 0.0103, 0.0073],
     "unit": "m", "base": []},
    {"key": "time_step_scale", "title": "Time-step scale `time.timeStepScale`", "scene": DAM,
     "kind": "dam", "path": "time.timeStepScale", "values": [1, 0.5, 0.25], "unit": "",
     "base": DAM_BASE},
]

# Beyond the sweeps: single runs at extreme values, simulation only (statistics, no meshes).
PROBES = [
    {"scene": DAM, "frames": DAM_FRAMES, "sets": DAM_BASE + ["fluid.viscosity=1000"]},
    {"scene": DAM, "frames": DAM_FRAMES, "sets": DAM_BASE + ["fluid.viscosity=10000"]},
    {"scene": DAM, "frames": DAM_FRAMES, "sets": DAM_BASE + ["fluid.speedOfSound=3"]},
    {"scene": CUBE, "frames": CUBE_FRAMES,
     "sets": CUBE_BASE + ["fluid.surfaceTension.coefficient=32"]},
    {"scene": CUBE, "frames": CUBE_FRAMES,
     "sets": CUBE_BASE + ["fluid.surfaceTension.coefficient=128"]},
]
# What each sweep shows: sentences written after reading the measured tables, with every number
# in them taken from this run's results (so that a re-run cannot leave a stale figure behind).
def pc(x, digits=2):
    """A fraction as a percentage with @a digits significant figures."""
    return f"{100 * x:.{digits}g}%"


def frontAt02(r):
    return r["front"][1]


def surge(r):
    t0, t1 = (f / FPS for f in DAM_FRONT_FRAMES)
    return (r["front"][1] - r["front"][0]) / (t1 - t0)


def listed(values, fmt_):
    return ", ".join(fmt_(v) for v in values)


def viscosityNote(rs):
    lo, mid, hi = rs
    steps = [r["substeps"] for r in rs]
    text = ("**What it shows.** The Mueller viscosity has to be made enormous before it shows: "
            f"from {lo['value']} to {mid['value']} Pa s the front at 0.2 s moves back by "
            f"{pc((frontAt02(lo) - frontAt02(mid)) / frontAt02(lo))} ({frontAt02(lo):.3f} to "
            f"{frontAt02(mid):.3f} m); at {hi['value']} Pa s the surge is slowed to "
            f"{surge(hi) / surge(lo):.2f} of its speed ({surge(hi):.2f} against "
            f"{surge(lo):.2f} m/s between 0.1 and 0.2 s). At the scene's {lo['value']} Pa s and "
            "this resolution the flow is governed by the artificial viscosity (alpha = 0.05) "
            "and the kernel's smoothing, not by mu. Viscosity also softens the impact: the "
            f"largest density error goes {listed([r['maxDensityError'] for r in rs], pc)}. "
            f"Sub-steps per frame: {listed(steps, lambda v: f'{v:.0f}')}")
    if steps[-1] > steps[0]:
        text += (f"; at {hi['value']} Pa s the viscous limit of the time step, "
                 "0.125 (h/2)^2 / nu (solver/TimeStep.h), is the one that binds.")
    else:
        text += "; the viscous limit of the time step does not bind in this range."
    return text


def surfaceTensionNote(rs):
    times = [r["roundTime"] for r in rs]
    if any(t is None for t in times):
        return ""
    return ("**What it shows.** A stronger Akinci coefficient rounds the cube faster: within "
            f"{ROUND_RATIO} R after {listed(times, lambda t: f'{t:.3f}')} s for "
            f"{listed([r['value'] for r in rs], str)}, as the capillary time "
            "sqrt(rho L^3 / sigma) would have it (halving per fourfold coefficient). It does not "
            "settle there; the drop keeps oscillating (the r_max/R columns). The cohesion "
            "compresses the drop against this scene's low speed of sound (10 m/s): the mean "
            f"density error goes {listed([r['meanDensityError'] for r in rs], pc)} and the "
            f"largest {listed([r['maxDensityError'] for r in rs], pc)}. Sub-steps per 1/240 s "
            f"frame: {listed([r['substeps'] for r in rs], lambda v: f'{v:.0f}')}.")


def speedOfSoundNote(rs):
    return ("**What it shows.** The speed of sound is the price of incompressibility: the mean "
            f"density error falls ({listed([r['meanDensityError'] for r in rs], pc)} for c_s = "
            f"{listed([r['value'] for r in rs], str)} m/s, about as 1/c_s^2), the largest one, "
            f"impact peaks, less ({listed([r['maxDensityError'] for r in rs], pc)}), while the "
            f"sub-steps grow with c_s ({listed([r['substeps'] for r in rs], lambda v: f'{v:.0f}')}"
            " per frame) and the solver's time with them. The flow itself barely changes: the "
            f"front at 0.2 s is {listed([frontAt02(r) for r in rs], lambda v: f'{v:.3f}')} m.")


def spacingNote(rs):
    first, last = rs[0], rs[-1]
    return ("**What it shows.** Finer particles run a little faster and further: the front at "
            f"0.2 s moves from {frontAt02(first) / DAM_WIDTH:.2f} a to "
            f"{frontAt02(last) / DAM_WIDTH:.2f} a between {first['particles']:,} and "
            f"{last['particles']:,} particles, so the coarse sweeps on this page are not "
            "converged in the front position (`validation.md` compares the front with Koshizuka "
            "and Oka's experiment). The sub-steps grow as 1/d "
            f"({listed([r['substeps'] for r in rs], lambda v: f'{v:.0f}')}: the step is "
            "0.4 h / c_s) and the particle count as 1/d^3, so the solver's work grows as 1/d^4. "
            f"The largest density error: {listed([r['maxDensityError'] for r in rs], pc)}; the "
            f"mean: {listed([r['meanDensityError'] for r in rs], pc)}.")


def timeStepNote(rs):
    return ("**What it shows.** Smaller sub-steps buy little here: halving the step doubles the "
            f"sub-steps ({listed([r['substeps'] for r in rs], lambda v: f'{v:.0f}')}) and the "
            "solver time, while the front at 0.2 s "
            f"({listed([frontAt02(r) for r in rs], lambda v: f'{v:.3f}')} m) and the mean "
            f"density error ({listed([r['meanDensityError'] for r in rs], pc)}) barely move. "
            f"The largest density error ({listed([r['maxDensityError'] for r in rs], pc)}) is a "
            "single particle at an impact, not an integration error; at scale 1 the step is "
            "set by 0.4 h / c_s in every frame, so what remains comes from the speed of sound "
            "and the resolution.")


NOTES = {"viscosity": viscosityNote, "surface_tension": surfaceTensionNote,
         "speed_of_sound": speedOfSoundNote, "spacing": spacingNote,
         "time_step_scale": timeStepNote}


def probeNotes(probes):
    """One sentence a probe, from its statistics and, for a stopped run, sph_sim's reason."""
    parts = []
    for p in probes:
        name = f"`{p['label']}`"
        if p["rc"] != 0:
            reason = p.get("error", "")
            why = ("the speed-of-sound check stopped it (particles outran c_s)"
                   if "faster than the speed of sound" in reason else f"it failed ({reason})")
            done = (f" in frame {p['frames'] + 1}, after {p['frames']} complete frames"
                    if "frames" in p else " in its first frame")
            parts.append(f"{name}: {why}{done}, with a clear message and exit status "
                         f"{reason.split(':')[0].replace('exit ', '') if reason else '?'}")
        else:
            parts.append(f"{name}: all {p['frames']} frames, largest density error "
                         f"{pc(p['maxDensityError'])}, fastest particle {p['maxSpeed']:.2f} m/s, "
                         f"{p['substeps']:.0f} sub-steps per frame (smallest "
                         f"{p['minTimeStep']:.2g} s)")
    text = ("**What they show.** " + "; ".join(parts) + ". No run goes on with particles "
            "faster than the speed of sound: each stays below it or stops, with the message, at "
            "the frame where the weakly compressible model no longer holds, its last good frame "
            "kept.")
    wild = [p for p in probes if p["rc"] == 0 and p.get("maxDensityError", 0) > 0.1]
    if wild:
        text += (" Below that limit a run can still end with density errors far beyond what the "
                 "model is meant for (" + ", ".join(f"{pc(p['maxDensityError'])} with "
                                                    f"`{p['label']}`" for p in wild) + ").")
    return text


class SweepError(Exception):
    """A step of the pipeline failed; the message names the command and what went wrong."""


def log(msg):
    print(f"parameter_sweeps: {msg}", file=sys.stderr, flush=True)


def findTool(name, envVar):
    path = os.environ.get(envVar)
    if path:
        if not os.access(path, os.X_OK):
            raise SweepError(f"${envVar}={path}: not an executable file")
        return path
    for build in ("build", "build-lead", "build-surfacing", "build-render"):
        cand = os.path.join(REPO, build, "tools", name, name)
        if os.access(cand, os.X_OK):
            return cand
    raise SweepError(f"{name}: not found in build*/tools/{name}/ (build it, or set ${envVar})")


def run(cmd, logPath):
    """Runs cmd with its output to logPath; returns (return code, elapsed seconds)."""
    start = time.monotonic()
    with open(logPath, "w") as out:
        proc = subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT)
    return proc.returncode, time.monotonic() - start


def tail(path, lines=3):
    with open(path, errors="replace") as f:
        text = f.read().strip().splitlines()
    return " / ".join(text[-lines:]) if text else "(no output)"


# ---------------------------------------------------------------------------------------------
# PLY (binary little endian, as sph_surface writes it)

PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
             "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
             "float": "f", "float32": "f", "double": "d", "float64": "d"}


def readPly(path):
    """Returns (vertices [(x, y, z)], faces [[i, j, k, ...]])."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise SweepError(f"{path}: not a PLY file")
    body = data.index(b"\n", end) + 1
    elements = []
    for line in data[:end].decode("ascii", "replace").splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "format" and words[1] != "binary_little_endian":
            raise SweepError(f"{path}: format {words[1]}, expected binary_little_endian")
        if words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            elements[-1][2].append(words[1:])
    verts, faces = [], []
    pos = body
    for name, count, props in elements:
        if all(p[0] != "list" for p in props):
            fmt = "<" + "".join(PLY_TYPES[p[0]] for p in props)
            size = struct.calcsize(fmt)
            names = [p[1] for p in props]
            if name == "vertex":
                ix, iy, iz = names.index("x"), names.index("y"), names.index("z")
                for rec in struct.iter_unpack(fmt, data[pos:pos + size * count]):
                    verts.append((rec[ix], rec[iy], rec[iz]))
            pos += size * count
        else:
            if len(props) != 1:
                raise SweepError(f"{path}: element {name}: only one list property is supported")
            _, countType, itemType, _ = props[0]
            cfmt, ifmt = "<" + PLY_TYPES[countType], PLY_TYPES[itemType]
            csize, isize = struct.calcsize(cfmt), struct.calcsize("<" + ifmt)
            for _ in range(count):
                (n,) = struct.unpack_from(cfmt, data, pos)
                pos += csize
                items = struct.unpack_from(f"<{n}{ifmt}", data, pos)
                pos += n * isize
                if name == "face":
                    faces.append(items)
    return verts, faces


def largestComponent(verts, faces):
    """Faces and vertex indices of the largest edge-connected piece of the mesh (drops spray)."""
    parent = list(range(len(verts)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for face in faces:
        r0 = find(face[0])
        for v in face[1:]:
            r = find(v)
            if r != r0:
                parent[r] = r0
    counts = {}
    for face in faces:
        root = find(face[0])
        counts[root] = counts.get(root, 0) + 1
    if not counts:
        return [], []
    best = max(counts, key=counts.get)
    keptFaces = [f for f in faces if find(f[0]) == best]
    keptVerts = sorted({v for f in keptFaces for v in f})
    return keptFaces, keptVerts


def damFront(path):
    verts, faces = readPly(path)
    _, kept = largestComponent(verts, faces)
    if not kept:
        raise SweepError(f"{path}: empty mesh")
    return max(verts[i][0] for i in kept)


def roundness(path):
    """Farthest vertex of the largest piece from its centroid, over the equal-volume radius."""
    verts, faces = readPly(path)
    kept, keptVerts = largestComponent(verts, faces)
    vol, cx, cy, cz = 0.0, 0.0, 0.0, 0.0
    for face in kept:
        a = verts[face[0]]
        for k in range(1, len(face) - 1):
            b, c = verts[face[k]], verts[face[k + 1]]
            v = (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                 + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
            vol += v
            cx += v * (a[0] + b[0] + c[0]) / 4.0
            cy += v * (a[1] + b[1] + c[1]) / 4.0
            cz += v * (a[2] + b[2] + c[2]) / 4.0
    if abs(vol) < 1e-12:
        raise SweepError(f"{path}: mesh encloses no volume")
    cx, cy, cz = cx / vol, cy / vol, cz / vol
    radius = (3.0 * abs(vol) / (4.0 * math.pi)) ** (1.0 / 3.0)
    far = max(math.dist(verts[i], (cx, cy, cz)) for i in keptVerts)
    return far / radius, abs(vol)


def readStats(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


# ---------------------------------------------------------------------------------------------
# One run: simulate, surface, measure, render one frame

def runOne(tools, work, sweep, value, threads):
    tag = f"{sweep['key']}_{value}"
    out = os.path.join(work, tag)
    os.makedirs(out, exist_ok=True)
    scene = os.path.join(REPO, sweep["scene"])
    stem = os.path.splitext(os.path.basename(scene))[0]
    frames = DAM_FRAMES if sweep["kind"] == "dam" else CUBE_FRAMES
    sets = list(sweep["base"]) + [f"{sweep['path']}={value}"]
    cmd = [tools["sim"], scene, "-o", os.path.join(out, "frames"), "--frames", str(frames),
           "--threads", str(threads), "-q", "--overwrite"]
    for s in sets:
        cmd += ["--set", s]
    shown = f"sph_sim {sweep['scene']} --frames {frames} " + " ".join(f"--set {s}" for s in sets)
    result = {"value": value, "command": shown}
    log(f"{shown}")
    rc, elapsed = run(cmd, os.path.join(out, "sim.log"))
    result["elapsed"] = elapsed
    statsPath = os.path.join(out, "frames", f"{stem}.stats.jsonl")
    stats = readStats(statsPath) if os.path.exists(statsPath) else []
    if rc != 0:
        result["error"] = f"exit {rc}: {tail(os.path.join(out, 'sim.log'))}"
        log(f"  failed: {result['error']}")
        result["framesDone"] = len(stats)
        return result
    if len(stats) != frames:
        raise SweepError(f"{statsPath}: {len(stats)} frames, expected {frames}")
    result["particles"] = stats[0]["particles"]
    result["maxDensityError"] = max(s["maxDensityError"] for s in stats)
    result["meanDensityError"] = sum(s["meanDensityError"] for s in stats) / len(stats)
    result["substeps"] = sum(s["substeps"] for s in stats) / len(stats)
    result["maxSubsteps"] = max(s["substeps"] for s in stats)
    result["simSeconds"] = sum(s["wallSeconds"] for s in stats)
    result["maxSpeed"] = max(s["maxSpeed"] for s in stats)
    result["finalKinetic"] = stats[-1]["kineticEnergy"]

    meshes = os.path.join(out, "meshes")
    vdbs = [os.path.join(out, "frames", f"{stem}_{i:04d}.vdb") for i in range(1, frames + 1)]
    rc, _ = run([tools["surface"], *vdbs, "-o", meshes], os.path.join(out, "surface.log"))
    if rc != 0:
        raise SweepError(f"sph_surface on {tag}: {tail(os.path.join(out, 'surface.log'))}")
    mesh = lambda i: os.path.join(meshes, f"{stem}_{i:04d}.ply")

    if sweep["kind"] == "dam":
        result["front"] = [damFront(mesh(i)) for i in DAM_FRONT_FRAMES]
        renderFrame, camera = DAM_RENDER_FRAME, DAM_CAMERA + ["--container", scene]
    else:
        series = [roundness(mesh(i))[0] for i in range(1, frames + 1)]
        result["roundSeries"] = series
        roundAt = next((i + 1 for i, r in enumerate(series) if r <= ROUND_RATIO), None)
        result["roundTime"] = roundAt / CUBE_FPS if roundAt else None
        renderFrame, camera = CUBE_RENDER_FRAME, CUBE_CAMERA

    one = os.path.join(out, "render_in")
    os.makedirs(one, exist_ok=True)
    shutil.copy(mesh(renderFrame), one)
    pngs = os.path.join(out, "render")
    rc, _ = run([tools["render"], one, "-o", pngs, "--size", IMAGE_SIZE, *camera, "-q"],
                os.path.join(out, "render.log"))
    if rc != 0:
        raise SweepError(f"sph_render on {tag}: {tail(os.path.join(out, 'render.log'))}")
    png = os.path.join(pngs, f"{stem}_{renderFrame:04d}.png")
    label = f"{sweep['path'].split('.')[-1]} = {value}"
    labelled = os.path.join(out, "labelled.png")
    convert(["convert", png, "-fill", "white", "-pointsize", "15", "-annotate", "+8+20", label,
             labelled])
    result["png"] = labelled
    log(f"  done in {elapsed:.1f} s")
    return result


def runProbe(tools, work, probe, index, threads):
    out = os.path.join(work, f"probe_{index}")
    scene = os.path.join(REPO, probe["scene"])
    stem = os.path.splitext(os.path.basename(scene))[0]
    cmd = [tools["sim"], scene, "-o", out, "--frames", str(probe["frames"]),
           "--threads", str(threads), "-q", "--overwrite"]
    for s in probe["sets"]:
        cmd += ["--set", s]
    shown = (f"sph_sim {probe['scene']} --frames {probe['frames']} "
             + " ".join(f"--set {s}" for s in probe["sets"]))
    log(shown)
    os.makedirs(out, exist_ok=True)
    rc, elapsed = run(cmd, os.path.join(work, f"probe_{index}.log"))
    result = {"command": shown, "elapsed": elapsed, "rc": rc, "label": probe["sets"][-1],
              "scene": probe["scene"]}
    statsPath = os.path.join(out, f"{stem}.stats.jsonl")
    stats = readStats(statsPath) if os.path.exists(statsPath) else []
    if rc != 0:
        result["error"] = f"exit {rc}: {tail(os.path.join(work, f'probe_{index}.log'))}"
        log(f"  failed: {result['error']}")
    if stats:
        result.update({
            "frames": len(stats), "time": stats[-1]["time"],
            "maxDensityError": max(s["maxDensityError"] for s in stats),
            "meanDensityError": sum(s["meanDensityError"] for s in stats) / len(stats),
            "substeps": sum(s["substeps"] for s in stats) / len(stats),
            "maxSubsteps": max(s["substeps"] for s in stats),
            "minTimeStep": min(s["minTimeStep"] for s in stats),
            "maxSpeed": max(s["maxSpeed"] for s in stats),
            "finalKinetic": stats[-1]["kineticEnergy"],
            "maxSpeedSeries": [s["maxSpeed"] for s in stats]})
    shutil.rmtree(out, ignore_errors=True)   # the frames are not needed, only the statistics
    log(f"  done in {elapsed:.1f} s")
    return result


def probeTable(probes):
    rows = ["| run | frames | max density error | mean density error | sub-steps per frame | "
            "smallest sub-step (s) | max speed (m/s) | kinetic energy at the end (J) | "
            "process wall (s) |", "|" + "---|" * 9]
    for p in probes:
        name = f"`{p['label']}` on `{p['scene']}`"
        if "frames" not in p:
            rows.append(f"| {name} | failed: `{p.get('error', '?')}` |" + " |" * 7)
            continue
        status = "" if p["rc"] == 0 else f" (failed: `{p['error']}`)"
        rows.append(f"| {name}{status} | {p['frames']} | {100 * p['maxDensityError']:.1f}% | "
                    f"{100 * p['meanDensityError']:.2f}% | {p['substeps']:.0f} "
                    f"(max {p['maxSubsteps']}) | {p['minTimeStep']:.2g} | {p['maxSpeed']:.2f} | "
                    f"{p['finalKinetic']:.3g} | {p['elapsed']:.0f} |")
    return "\n".join(rows)


def convert(cmd):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SweepError(f"{' '.join(cmd)}: {proc.stderr.strip() or 'failed'}")


def makeStrip(sweep, results):
    pngs = [r["png"] for r in results if "png" in r]
    if not pngs:
        return None
    name = f"sweep_{sweep['key']}.png"
    dest = os.path.join(IMAGES, name)
    tmp = os.path.join(IMAGES, f".{name}.tmp.png")
    convert(["convert", *pngs, "+append", "-strip", tmp])
    if os.path.getsize(tmp) > MAX_IMAGE_BYTES:
        convert(["convert", tmp, "-colors", "255", tmp])
    os.replace(tmp, dest)
    return name


# ---------------------------------------------------------------------------------------------
# The page

def fmt(x, digits=3):
    return "-" if x is None else f"{x:.{digits}g}"


def sweepTable(sweep, results):
    unit = f" ({sweep['unit']})" if sweep["unit"] else ""
    rows = []
    if sweep["kind"] == "dam":
        t0, t1 = (f / FPS for f in DAM_FRONT_FRAMES)
        rows.append(f"| {sweep['path']}{unit} | particles | front x at {t0:g} s (m) | "
                    f"front x at {t1:g} s (m) | x/a at {t1:g} s | surge speed {t0:g}-{t1:g} s "
                    "(m/s) | max density error | mean density error | sub-steps per frame | "
                    "max speed (m/s) | sim wall (s) | process wall (s) |")
        rows.append("|" + "---|" * 12)
        for r in results:
            if "error" in r:
                rows.append(f"| {r['value']} | failed after {r['framesDone']} frames: "
                            f"`{r['error']}` |" + " |" * 10)
                continue
            x0, x1 = r["front"]
            rows.append(f"| {r['value']} | {r['particles']} | {x0:.3f} | {x1:.3f} | "
                        f"{x1 / DAM_WIDTH:.2f} | {(x1 - x0) / (t1 - t0):.2f} | "
                        f"{100 * r['maxDensityError']:.2f}% | {100 * r['meanDensityError']:.3f}% | "
                        f"{r['substeps']:.1f} (max {r['maxSubsteps']}) | {r['maxSpeed']:.2f} | "
                        f"{r['simSeconds']:.1f} | {r['elapsed']:.1f} |")
    else:
        probes = CUBE_PROBES
        rows.append(f"| {sweep['path']}{unit} | particles | round after (s) | "
                    + " | ".join(f"r_max/R at {f / CUBE_FPS:g} s" for f in probes)
                    + " | max density error | mean density error | sub-steps per frame | "
                    "sim wall (s) | process wall (s) |")
        rows.append("|" + "---|" * (3 + len(probes) + 5))
        for r in results:
            if "error" in r:
                rows.append(f"| {r['value']} | failed after {r['framesDone']} frames: "
                            f"`{r['error']}` |" + " |" * (len(probes) + 6))
                continue
            s = r["roundSeries"]
            rt = (f"not within {CUBE_FRAMES / CUBE_FPS:g} s" if r["roundTime"] is None
                  else f"{r['roundTime']:.3f}")
            rows.append(f"| {r['value']} | {r['particles']} | {rt} | "
                        + " | ".join(f"{s[f - 1]:.3f}" for f in probes)
                        + f" | {100 * r['maxDensityError']:.2f}% | "
                        f"{100 * r['meanDensityError']:.3f}% | "
                        f"{r['substeps']:.1f} (max {r['maxSubsteps']}) | "
                        f"{r['simSeconds']:.1f} | {r['elapsed']:.1f} |")
    return "\n".join(rows)


def machine():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def writeDoc(res):
    lines = ["# The influence of the parameters", "",
             "<!-- Generated by scripts/parameter_sweeps.sh (parameter_sweeps.py): do not edit by "
             "hand. -->", "",
             "Each sweep changes one scene value with `sph_sim --set` on an example scene at a",
             "coarse resolution and a short duration, surfaces every frame with `sph_surface`",
             "(our marching cubes, iso 0.5) and renders one frame of each run with `sph_render`",
             "from the same fixed camera (left to right: the values in the table's order).",
             "Every number below was measured by the script in this run:", "",
             "```sh",
             "bash scripts/parameter_sweeps.sh   # runs parameter_sweeps.py; needs ImageMagick",
             "```", "",
             f"Machine: {res['machine']}; load average {res['loadStart']} at the start and "
             f"{res['loadEnd']} at the end (shared with other jobs), `--threads "
             f"{res['threads']}`; the whole script took {res['total'] / 60:.1f} min on "
             f"{res['date']}. The solver is deterministic (the same result for any thread",
             "count), so every column but the wall times comes back identical on every run.", "",
             "How the columns are measured:", "",
             f"- **front x**: the dam-break surge front, the largest x of the largest connected "
             f"piece of the surface mesh (spray dropped), at the given time; x/a with the column "
             f"width a = {DAM_WIDTH} m (x/a = 1 at the start; the far wall is at 4a). **surge "
             "speed**: the front's advance between the two times over their difference.",
             "- **round after**: cube to sphere, the first frame at which the farthest vertex of "
             f"the surface from its centroid lies within {ROUND_RATIO} R, R the radius of the "
             "sphere of the mesh's own enclosed volume (a cube's corner is at 1.40 R; the meshed "
             "cube at t = 1/240 s is at about 1.2 to 1.25 R). r_max/R is that ratio at the given "
             "times; after rounding it keeps oscillating by a few per cent (surface waves).",
             "- **density error**: from `stats.jsonl`, the largest `maxDensityError` over all "
             "frames and the mean of `meanDensityError` over the frames (|rho - rho0| / rho0).",
             "- **sub-steps per frame**: mean (and largest) `substeps` of the frames.",
             "- **sim wall**: sum of the frames' `wallSeconds`, the solver's sub-steps only; "
             "**process wall**: the whole `sph_sim` run, including the set-up and writing the VDB "
             "frames (rasterising the density), which in the runs of 2,000 particles or fewer "
             "takes most of the time. Wall times depend on the load of the machine; the other "
             "columns do not.",
             ""]
    for sweep in SWEEPS:
        results = res["sweeps"][sweep["key"]]
        lines += [f"## {sweep['title']}", ""]
        scene = sweep["scene"]
        base = " ".join(f"`--set {s}`" for s in sweep["base"]) or "the scene's own resolution"
        frame = DAM_RENDER_FRAME if sweep["kind"] == "dam" else CUBE_RENDER_FRAME
        fps = FPS if sweep["kind"] == "dam" else CUBE_FPS
        lines += [f"`{scene}`, {base}, values {', '.join(str(r['value']) for r in results)}; "
                  f"pictures at t = {frame / fps:g} s (frame {frame}).", ""]
        if res["images"].get(sweep["key"]):
            lines += [f"![{sweep['key']} sweep](images/{res['images'][sweep['key']]})", ""]
        lines += [sweepTable(sweep, results), ""]
        lines += ["Commands:", "", "```sh"] + [r["command"] for r in results] + ["```", ""]
        note = NOTES[sweep["key"]](results) if all("error" not in r for r in results) else ""
        if note:
            lines += [note, ""]
    if res.get("probes"):
        lines += ["## Beyond the sweeps: extreme values", "",
                  "Single runs far outside the useful range, with the same base settings as the "
                  "sweeps above (statistics only, no pictures):", "",
                  probeTable(res["probes"]), "", "Commands:", "", "```sh"]
        lines += [p["command"] for p in res["probes"]] + ["```", ""]
        lines += [probeNotes(res["probes"]), ""]
    tmp = DOC + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines).rstrip() + "\n")
    os.replace(tmp, DOC)
    log(f"wrote {DOC}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--threads", type=int, default=2, help="sph_sim --threads (default 2)")
    parser.add_argument("--keep", action="store_true", help="keep the work directory")
    parser.add_argument("--only", help="comma-separated sweep keys (default: all)")
    parser.add_argument("--doc-only", metavar="RESULTS",
                        help="rewrite docs/parameters.md from a results.json of an earlier run")
    args = parser.parse_args()

    if args.doc_only:
        with open(args.doc_only) as f:
            writeDoc(json.load(f))
        return 0
    keys = args.only.split(",") if args.only else [s["key"] for s in SWEEPS]
    unknown = set(keys) - {s["key"] for s in SWEEPS}
    if unknown:
        raise SweepError(f"--only: unknown sweep {', '.join(sorted(unknown))}")
    if shutil.which("convert") is None:
        raise SweepError("ImageMagick's convert not found (apt-get install -y imagemagick)")
    tools = {"sim": findTool("sph_sim", "SPH_SIM"),
             "surface": findTool("sph_surface", "SPH_SURFACE"),
             "render": findTool("sph_render", "SPH_RENDER")}
    for name, path in tools.items():
        log(f"{name}: {path}")
    os.makedirs(IMAGES, exist_ok=True)
    work = tempfile.mkdtemp(prefix="sph_sweeps_", dir="/tmp")
    log(f"work directory {work}")
    start = time.monotonic()
    res = {"machine": machine(), "threads": args.threads, "sweeps": {}, "images": {},
           "loadStart": ", ".join(f"{x:.1f}" for x in os.getloadavg()),
           "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    try:
        for sweep in SWEEPS:
            if sweep["key"] not in keys:
                continue
            results = [runOne(tools, work, sweep, v, args.threads) for v in sweep["values"]]
            res["sweeps"][sweep["key"]] = results
            res["images"][sweep["key"]] = makeStrip(sweep, results)
        if not args.only:
            res["probes"] = [runProbe(tools, work, p, i, args.threads)
                             for i, p in enumerate(PROBES)]
        res["total"] = time.monotonic() - start
        res["loadEnd"] = ", ".join(f"{x:.1f}" for x in os.getloadavg())
        with open(os.path.join(work, "results.json"), "w") as f:
            json.dump(res, f, indent=1)
        if args.only:
            log(f"--only: not rewriting {DOC}; results in {work}/results.json")
        else:
            writeDoc(res)
    finally:
        if args.keep:
            log(f"kept {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except SweepError as e:
        log(f"error: {e}")
        sys.exit(1)
    except KeyboardInterrupt:
        log("interrupted")
        sys.exit(130)
