#!/usr/bin/python3
"""Driver of the DCC checks (ctest label `dcc`): frame files as Blender and python3-openvdb
see them. Run with /usr/bin/python3 (Debian's python3-openvdb only works there).

    dcc_test.py setup          --work DIR --sim SPH_SIM --surface SPH_SURFACE --scenes DIR
                               --whitewater SPH_WHITEWATER
    dcc_test.py pyopenvdb      --work DIR
    dcc_test.py blender_volume --work DIR     (SPH_DCC_IMAGE_OUT=x.png also saves the render)
    dcc_test.py blender_mesh   --work DIR
    dcc_test.py blender_obstacles --work DIR
    dcc_test.py blender_whitewater --work DIR
    dcc_test.py cleanup        --work DIR

`setup` makes a 4-frame dam break (coarse, 10 fps so the frames differ) with every grid, a
1-frame cube_to_sphere meshed by sph_surface as OBJ and PLY, a 1-frame forces (its still sphere
obstacle, forces_obstacles.ply) and a 3-frame wave_tank (its moving paddle,
wave_tank_obstacles_0001.ply ...), and sph_whitewater's point clouds of the dam break. Missing Blender or pyopenvdb is a failure, not a skip:
scripts/install-deps.sh installs both."""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import vdbheader  # noqa: E402

FRAMES = 4
DAM_SPACING = 0.0146
DAM_FPS = 10
TANK_FRAMES = 3
TANK_FPS = 20  # the paddle (1.2 Hz) is 9, 17 and 23 mm out at frames 1, 2, 3
TANK_SPACING = 0.025
SOURCE = os.path.dirname(os.path.dirname(HERE))
LEAF_DIM = 8  # OpenVDB leaf nodes are 8^3 voxels (Tree_*_5_4_3)
METADATA_KEYS = ["frame", "time", "fps", "sceneName", "voxelSize", "supportRadius",
                 "particleMass", "restDensity", "particleSpacing", "particleCount", "isoValue",
                 "surfaceKernel", "densityKernel", "lengthUnit", "timeUnit", "creator"]


def fail(message):
    print(f"dcc_test: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def run(cmd, timeout=120):
    print("+ " + " ".join(cmd), flush=True)
    result = subprocess.run(cmd, timeout=timeout)
    check(result.returncode == 0, f"exit status {result.returncode}: {' '.join(cmd)}")


def framePaths(work):
    return [os.path.join(work, "frames", f"dam_break_{i:04d}.vdb") for i in range(1, FRAMES + 1)]


def setup(args):
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    frames = os.path.join(args.work, "frames")
    run([args.sim, os.path.join(args.scenes, "dam_break.json"), "-o", frames, "-q",
         "--frames", str(FRAMES), "--set", f"particles.spacing={DAM_SPACING}",
         "--set", f"time.fps={DAM_FPS}"])
    blob = os.path.join(args.work, "blob")
    run([args.sim, os.path.join(args.scenes, "cube_to_sphere.json"), "-o", blob, "-q",
         "--frames", "1", "--set", "particles.spacing=0.01"])
    for fmt in ("obj", "ply"):
        run([args.surface, os.path.join(blob, "cube_to_sphere_0001.vdb"),
             "-o", os.path.join(args.work, "meshes"), "--format", fmt])
    for path in framePaths(args.work):
        check(os.path.isfile(path), f"{path}: sph_sim did not write it")
    # Anisotropic kernels: in sph_sim's frames, and by sph_surface from an isotropic frame's
    # points; the two meshes must agree.
    run([args.sim, os.path.join(args.scenes, "cube_to_sphere.json"), "-o", blob + "_aniso", "-q",
         "--frames", "1", "--set", "particles.spacing=0.01",
         "--set", "output.surfaceKernel=anisotropic"])
    run([args.surface, os.path.join(blob + "_aniso", "cube_to_sphere_0001.vdb"),
         "-o", os.path.join(args.work, "meshes_aniso_sim")])
    run([args.surface, os.path.join(blob, "cube_to_sphere_0001.vdb"),
         "-o", os.path.join(args.work, "meshes_aniso_surface"), "--kernel", "anisotropic"])
    iso, fromSim, fromSurface = (
        meshFileFacts(os.path.join(args.work, folder, "cube_to_sphere_0001.ply"))
        for folder in ("meshes", "meshes_aniso_sim", "meshes_aniso_surface"))
    for a in range(3):
        for end in ("min", "max"):
            check(abs(fromSim[end][a] - fromSurface[end][a]) < 1e-4,
                  f"anisotropic meshes of sph_sim and sph_surface differ: {fromSim} {fromSurface}")
    # Another surface (the files differ), moved out by the flat-surface shift to where the
    # isotropic one is: the same bounds within a spacing (0.01).
    isoPath, anisoPath = (os.path.join(args.work, folder, "cube_to_sphere_0001.ply")
                          for folder in ("meshes", "meshes_aniso_sim"))
    with open(isoPath, "rb") as a, open(anisoPath, "rb") as b:
        check(a.read() != b.read(), "the anisotropic mesh is the isotropic one")
    for a in range(3):
        for end in ("min", "max"):
            check(abs(fromSim[end][a] - iso[end][a]) < 0.01,
                  f"the anisotropic mesh is not where the isotropic one is: {fromSim} {iso}")
    # Obstacles: a still sphere (one mesh) and a moving paddle (one mesh a frame).
    run([args.sim, os.path.join(args.scenes, "forces.json"), "-o", os.path.join(args.work, "still"),
         "-q", "--frames", "1", "--set", "particles.spacing=0.04", "--no-points"])
    check(os.path.isfile(stillObstaclesPath(args.work)),
          f"{stillObstaclesPath(args.work)}: sph_sim did not write it")
    run([args.sim, os.path.join(args.scenes, "wave_tank.json"), "-o", tankFolder(args.work),
         "-q", "--frames", str(TANK_FRAMES), "--set", f"particles.spacing={TANK_SPACING}",
         "--set", f"time.fps={TANK_FPS}", "--no-points"])
    for frame in range(1, TANK_FRAMES + 1):
        for path in tankPaths(args.work, frame):
            check(os.path.isfile(path), f"{path}: sph_sim did not write it")
    # Whitewater of the dam break's frames (generous rates: 4 coarse frames).
    run([args.whitewater, frames, "-o", whitewaterFolder(args.work), "--container",
         os.path.join(args.scenes, "dam_break.json"), "--trapped-air-rate", "3000",
         "--wave-crest-rate", "3000"])
    for path in whitewaterPaths(args.work):
        check(os.path.isfile(path), f"{path}: sph_whitewater did not write it")


def whitewaterFolder(work):
    return os.path.join(work, "whitewater")


def whitewaterPaths(work):
    return [os.path.join(whitewaterFolder(work), f"dam_break_{i:04d}.ply")
            for i in range(1, FRAMES + 1)]


def stillObstaclesPath(work):
    return os.path.join(work, "still", "forces_obstacles.ply")


def tankFolder(work):
    return os.path.join(work, "tank")


def tankPaths(work, frame):
    """The VDB frame and the obstacle mesh of frame @a frame of the wave tank."""
    return (os.path.join(tankFolder(work), f"wave_tank_{frame:04d}.vdb"),
            os.path.join(tankFolder(work), f"wave_tank_obstacles_{frame:04d}.ply"))


def importPyopenvdb():
    try:
        import pyopenvdb
    except ImportError as e:
        fail(f"cannot import pyopenvdb with {sys.executable} ({e}); install python3-openvdb "
             "(bash scripts/install-deps.sh)")
    return pyopenvdb


def checkMetadata(where, meta, frame):
    missing = [k for k in METADATA_KEYS if k not in meta]
    check(not missing, f"{where}: metadata keys missing: {missing}")
    check(meta["frame"] == frame, f"{where}: frame {meta['frame']}, expected {frame}")
    check(math.isclose(meta["fps"], DAM_FPS), f"{where}: fps {meta['fps']}")
    check(math.isclose(meta["time"], frame / DAM_FPS, rel_tol=1e-9),
          f"{where}: time {meta['time']}, expected {frame / DAM_FPS}")
    check(meta["sceneName"] == "dam_break", f"{where}: sceneName {meta['sceneName']!r}")
    check(math.isclose(meta["particleSpacing"], DAM_SPACING, rel_tol=1e-6),
          f"{where}: particleSpacing {meta['particleSpacing']}")
    check(meta["restDensity"] == 1000.0, f"{where}: restDensity {meta['restDensity']}")
    check(meta["isoValue"] == 0.5, f"{where}: isoValue {meta['isoValue']}")
    check(meta["surfaceKernel"] == "isotropic", f"{where}: surfaceKernel {meta['surfaceKernel']}")
    check(meta["lengthUnit"] == "m" and meta["timeUnit"] == "s",
          f"{where}: units {meta['lengthUnit']!r} {meta['timeUnit']!r}")
    check(meta["creator"].startswith("sphvdb "), f"{where}: creator {meta['creator']!r}")
    check(meta["particleCount"] == 2000, f"{where}: particleCount {meta['particleCount']}")


def pyopenvdbCheck(args):
    vdb = importPyopenvdb()
    path = framePaths(args.work)[0]
    fileMeta = vdb.readMetadata(path)
    checkMetadata(f"{path}: file", fileMeta, 1)
    voxel = fileMeta["voxelSize"]
    aniso = os.path.join(args.work, "blob_aniso", "cube_to_sphere_0001.vdb")
    check(vdb.readMetadata(aniso)["surfaceKernel"] == "anisotropic",
          f"{aniso}: surfaceKernel is not anisotropic")

    density = vdb.read(path, "density")
    check(isinstance(density, vdb.FloatGrid), f"{path}: density is {type(density).__name__}")
    check(density.gridClass == vdb.GridClass.FOG_VOLUME, f"{path}: density class "
          f"{density.gridClass}")
    check(math.isclose(density.transform.voxelSize()[0], voxel, rel_tol=1e-6),
          f"{path}: density voxel {density.transform.voxelSize()} != metadata {voxel}")
    lo, hi = density.evalMinMax()
    check(density.background == 0.0 and lo >= 0.0 and 0.9 < hi < 1.6,
          f"{path}: density background {density.background}, range [{lo}, {hi}]")
    # The column (0..0.146 x 0..0.292 x 0..0.146 m at t=0) is still there at frame 1: its
    # centre is full of fluid.
    centre = tuple(int(round(c / voxel)) for c in (0.05, 0.08, 0.073))
    check(density.getConstAccessor().getValue(centre) > 0.5,
          f"{path}: density at the column centre {centre} is "
          f"{density.getConstAccessor().getValue(centre)}")

    vel = vdb.read(path, "vel")
    check(isinstance(vel, vdb.Vec3SGrid), f"{path}: vel is {type(vel).__name__}")
    check(vel.vectorType == vdb.VectorType.CONTRAVARIANT_RELATIVE,
          f"{path}: vel vector type {vel.vectorType}")
    check(vel.activeVoxelCount() == density.activeVoxelCount(),
          f"{path}: vel has {vel.activeVoxelCount()} active voxels, density "
          f"{density.activeVoxelCount()}")
    v = vel.getConstAccessor().getValue(centre)
    check(v[1] < 0.0, f"{path}: the collapsing column moves down, vel at the centre is {v}")

    surface = vdb.read(path, "surface")
    check(isinstance(surface, vdb.FloatGrid), f"{path}: surface is {type(surface).__name__}")
    check(surface.gridClass == vdb.GridClass.LEVEL_SET, f"{path}: surface class "
          f"{surface.gridClass}")
    check(surface.background > 0.0 and surface.getConstAccessor().getValue(centre) < 0.0,
          f"{path}: surface background {surface.background}, value at the centre "
          f"{surface.getConstAccessor().getValue(centre)} (negative inside expected)")

    for grid in (density, vel, surface):
        checkMetadata(f"{path}: grid {grid.name}", grid.metadata, 1)

    # Every grid of the frame lists and reads in pyopenvdb (a file holding a PointDataGrid
    # would not even list: "Tree_ptdataidx32_5_4_3 is not a supported OpenVDB grid type").
    listed = {g.name: type(g).__name__ for g in vdb.readAllGridMetadata(path)}
    check(sorted(listed) == ["density", "surface", "vel"], f"{path}: grids {listed}")
    for name in listed:
        grid = vdb.read(path, name)
        check(grid.activeVoxelCount() > 0, f"{path}: {name} read with no active voxels")
    # The particles are their own file, DIR/points/<stem>_NNNN.vdb; pyopenvdb 10 cannot
    # load PointDataGrids, so its grid list comes from the file itself.
    pointsPath = os.path.join(os.path.dirname(path), "points", os.path.basename(path))
    check(os.path.isfile(pointsPath), f"{pointsPath}: sph_sim did not write it")
    _, grids = vdbheader.readGrids(pointsPath)
    types = {g["name"]: g["type"] for g in grids}
    check(types == {"points": "Tree_ptdataidx32_5_4_3"}, f"{pointsPath}: grids {types}")
    checkMetadata(f"{pointsPath}: grid points", grids[0]["metadata"], 1)
    # The example of docs/dcc.md runs on the frame and reads every grid.
    example = os.path.join(SOURCE, "docs", "examples", "read_frame.py")
    out = subprocess.run([sys.executable, example, path], capture_output=True, text=True)
    check(out.returncode == 0, f"{example} {path}: exit {out.returncode}: {out.stderr}")
    for name in ("density", "surface", "vel"):
        check(any(line.startswith(name + ":") and "active voxels" in line
                  for line in out.stdout.splitlines()),
              f"{example}: no line for grid {name} in:\n{out.stdout}")
    print(f"dcc_test: pyopenvdb: {path}: grids {listed}; {pointsPath}: {types}; "
          f"metadata {fileMeta}")


def leafBounds(grid):
    """Blender 3.4's volume bounds of one grid: indexToWorld of evalLeafBoundingBox."""
    meta = grid["metadata"]
    lo = [math.floor(c / LEAF_DIM) * LEAF_DIM for c in meta["file_bbox_min"]]
    hi = [math.floor(c / LEAF_DIM) * LEAF_DIM + LEAF_DIM - 1 for c in meta["file_bbox_max"]]
    s, t = grid["scale"], grid["translation"]
    return ([lo[i] * s[i] + t[i] for i in range(3)], [hi[i] * s[i] + t[i] for i in range(3)])


def blenderVolume(args):
    expected = {"frames": [], "voxel": None, "support": None}
    for frame, path in enumerate(framePaths(args.work), start=1):
        fileMeta, grids = vdbheader.readGrids(path)
        expected["voxel"], expected["support"] = fileMeta["voxelSize"], fileMeta["supportRadius"]
        lo, hi = [math.inf] * 3, [-math.inf] * 3
        for grid in grids:
            glo, ghi = leafBounds(grid)
            lo, hi = [min(a, b) for a, b in zip(lo, glo)], [max(a, b) for a, b in zip(hi, ghi)]
        density = next(g for g in grids if g["name"] == "density")["metadata"]
        v = fileMeta["voxelSize"]
        expected["frames"].append({
            "frame": frame, "path": path, "min": lo, "max": hi,
            "fluidMin": [(c - 0.5) * v for c in density["file_bbox_min"]],
            "fluidMax": [(c + 0.5) * v for c in density["file_bbox_max"]]})
    expectedPath = os.path.join(args.work, "volume_expected.json")
    with open(expectedPath, "w") as f:
        json.dump(expected, f, indent=1)
    runBlender("blender_volume.py", [expectedPath, os.path.join(args.work, "render.png"),
                                     os.environ.get("SPH_DCC_IMAGE_OUT", "")])


def meshFileFacts(path):
    """Vertex and face counts and vertex bounds read from the file itself."""
    verts = []
    faces = 0
    if path.endswith(".obj"):
        with open(path) as f:
            for line in f:
                if line.startswith("v "):
                    verts.append([float(x) for x in line.split()[1:4]])
                elif line.startswith("f "):
                    faces += 1
    else:
        import struct
        with open(path, "rb") as f:
            data = f.read()
        end = data.index(b"end_header\n") + len(b"end_header\n")
        header = data[:end].decode("ascii").splitlines()
        check(header[1] == "format binary_little_endian 1.0", f"{path}: {header[1]}")
        nverts = int(next(l for l in header if l.startswith("element vertex")).split()[2])
        faces = int(next(l for l in header if l.startswith("element face")).split()[2])
        props = [l for l in header if l.startswith("property float")]
        stride = 4 * len(props)
        for i in range(nverts):
            verts.append(list(struct.unpack_from("<3f", data, end + i * stride)))
    lo = [min(v[i] for v in verts) for i in range(3)]
    hi = [max(v[i] for v in verts) for i in range(3)]
    return {"path": path, "vertices": len(verts), "faces": faces, "min": lo, "max": hi}


def blenderMesh(args):
    facts = [meshFileFacts(os.path.join(args.work, "meshes", "cube_to_sphere_0001." + ext))
             for ext in ("obj", "ply")]
    facts.append(meshFileFacts(stillObstaclesPath(args.work)))  # sph_sim's sphere obstacle
    expectedPath = os.path.join(args.work, "mesh_expected.json")
    with open(expectedPath, "w") as f:
        json.dump(facts, f, indent=1)
    runBlender("blender_mesh.py", [expectedPath])


def blenderObstacles(args):
    with open(os.path.join(SOURCE, "scenes", "wave_tank.json")) as f:
        paddle = json.load(f)["obstacles"][0]
    check(paddle["motion"]["type"] == "oscillation" and paddle["motion"]["direction"] == [1, 0, 0]
          and paddle["motion"].get("phase", 0) == 0,
          f"scenes/wave_tank.json: the paddle's motion changed: {paddle['motion']}")
    meshes, vdbs = [], []
    for frame in range(1, TANK_FRAMES + 1):
        vdb, ply = tankPaths(args.work, frame)
        fileMeta, _ = vdbheader.readGrids(vdb)
        check(fileMeta["frame"] == frame, f"{vdb}: frame {fileMeta['frame']}")
        facts = meshFileFacts(ply)
        facts.update(frame=frame, time=fileMeta["time"])
        meshes.append(facts)
        vdbs.append(vdb)
    expected = {"folder": tankFolder(args.work), "stem": "wave_tank", "meshes": meshes,
                "vdbs": vdbs, "docs": os.path.join(SOURCE, "docs", "dcc.md"),
                "paddle": {"min": paddle["min"], "max": paddle["max"],
                           "amplitude": paddle["motion"]["amplitude"],
                           "frequency": paddle["motion"]["frequency"]}}
    expectedPath = os.path.join(args.work, "obstacles_expected.json")
    with open(expectedPath, "w") as f:
        json.dump(expected, f, indent=1)
    runBlender("blender_obstacles.py", [expectedPath])


def blenderWhitewater(args):
    clouds = []
    for frame, path in enumerate(whitewaterPaths(args.work), start=1):
        facts = pointCloudFacts(path)
        facts.update(frame=frame, path=path)
        clouds.append(facts)
    expected = {"folder": whitewaterFolder(args.work), "stem": "dam_break", "radius": 0.003,
                "clouds": clouds, "docs": os.path.join(SOURCE, "docs", "dcc.md")}
    expectedPath = os.path.join(args.work, "whitewater_expected.json")
    with open(expectedPath, "w") as f:
        json.dump(expected, f, indent=1)
    runBlender("blender_whitewater.py", [expectedPath])


def pointCloudFacts(path):
    """Vertex count and bounds of sph_whitewater's binary PLY (x y z vx vy vz float, kind
    uchar, id uint)."""
    import struct
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    count = int(header.split("element vertex ")[1].split()[0])
    check("format binary_little_endian" in header, f"{path}: not little-endian binary")
    check(len(data) - end == 29 * count, f"{path}: {len(data) - end} body bytes for {count}")
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for k in range(count):
        p = struct.unpack_from("<3f", data, end + 29 * k)
        for a in range(3):
            lo[a], hi[a] = min(lo[a], p[a]), max(hi[a], p[a])
    return {"vertices": count, "min": lo, "max": hi}


def runBlender(script, scriptArgs):
    blender = shutil.which("blender")
    check(blender is not None, "`blender` is not on PATH; install Debian's blender "
          "(bash scripts/install-deps.sh)")
    cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1",
           "-P", os.path.join(HERE, script), "--", *scriptArgs]
    print("+ " + " ".join(cmd), flush=True)
    result = subprocess.run(cmd, timeout=150, capture_output=True, text=True)
    sys.stdout.write(result.stdout)
    sys.stderr.write(result.stderr)
    check(result.returncode == 0, f"{script} failed in Blender (exit status "
          f"{result.returncode})")
    check("dcc_blender: OK" in result.stdout, f"{script} did not report OK")


def cleanup(args):
    shutil.rmtree(args.work, ignore_errors=True)
    check(not os.path.exists(args.work), f"{args.work}: could not remove it")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("step", choices=["setup", "pyopenvdb", "blender_volume",
                                         "blender_mesh", "blender_obstacles",
                                         "blender_whitewater", "cleanup"])
    parser.add_argument("--work", required=True)
    parser.add_argument("--sim")
    parser.add_argument("--surface")
    parser.add_argument("--scenes")
    parser.add_argument("--whitewater")
    args = parser.parse_args()
    if args.step == "setup":
        check(args.sim and args.surface and args.scenes and args.whitewater,
              "setup needs --sim --surface --scenes --whitewater")
        setup(args)
    elif args.step == "pyopenvdb":
        pyopenvdbCheck(args)
    elif args.step == "blender_volume":
        blenderVolume(args)
    elif args.step == "blender_mesh":
        blenderMesh(args)
    elif args.step == "blender_obstacles":
        blenderObstacles(args)
    elif args.step == "blender_whitewater":
        blenderWhitewater(args)
    else:
        cleanup(args)
    print(f"dcc_test: {args.step}: OK")


if __name__ == "__main__":
    main()
