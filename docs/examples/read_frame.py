"""Lists the grids of an sph_sim frame and reads each one with Debian's pyopenvdb.

    /usr/bin/python3 docs/examples/read_frame.py DIR/<stem>_0001.vdb

(The frame's particles are DIR/points/<stem>_0001.vdb, a PointDataGrid pyopenvdb 10 cannot
read; docs/dcc.md.)"""
import sys

import pyopenvdb as vdb

path = sys.argv[1]
print("file metadata:", vdb.readMetadata(path))
for meta in vdb.readAllGridMetadata(path):        # every grid, without its voxels
    grid = vdb.read(path, meta.name)                  # this grid with its voxels
    lo, hi = grid.evalActiveVoxelBoundingBox()
    print(f"{grid.name}: {type(grid).__name__}, {grid.gridClass}, "
          f"{grid.activeVoxelCount()} active voxels in {lo}..{hi}, "
          f"voxel {grid.transform.voxelSize()[0]} m, value range {grid.evalMinMax()}")
