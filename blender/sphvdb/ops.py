"""The add-on's operators: export the scene file, bake (sph_sim in the background), load the
frames, free the cache."""

import glob
import math
import os
import shutil
import subprocess
import tempfile

import bpy

from . import export


def cacheFolder(context):
    path = context.scene.sphvdb.cache_dir
    if path.startswith("//") and not bpy.data.filepath:
        return os.path.join(tempfile.gettempdir(), "sphvdb_cache", path[2:])
    return os.path.abspath(bpy.path.abspath(path))


def framesFolder(context):
    return os.path.join(cacheFolder(context), "frames")


def simProgram(context):
    prefs = context.preferences.addons[__package__].preferences
    return prefs.sph_sim or os.environ.get("SPHVDB_SIM") or shutil.which("sph_sim") or "sph_sim"


def surfaceProgram(context):
    """sph_surface: the preference, $SPHVDB_SURFACE, beside sph_sim (the build's
    tools/sph_sim/sph_sim and tools/sph_surface/sph_surface, or one bin folder), PATH."""
    prefs = context.preferences.addons[__package__].preferences
    if prefs.sph_surface:
        return prefs.sph_surface
    if os.environ.get("SPHVDB_SURFACE"):
        return os.environ["SPHVDB_SURFACE"]
    sim = shutil.which(simProgram(context)) or simProgram(context)
    here = os.path.dirname(os.path.abspath(sim))
    for candidate in (os.path.join(here, "sph_surface"),
                      os.path.join(os.path.dirname(here), "sph_surface", "sph_surface")):
        if os.access(candidate, os.X_OK):
            return candidate
    return shutil.which("sph_surface") or "sph_surface"


def meshesFolder(context):
    return os.path.join(cacheFolder(context), "meshes")


def framePaths(context):
    stem = export.sceneName(context.scene.sphvdb)
    return sorted(glob.glob(os.path.join(glob.escape(framesFolder(context)), stem + "_[0-9][0-9][0-9][0-9].vdb")))


def statsLines(context):
    path = os.path.join(framesFolder(context), export.sceneName(context.scene.sphvdb) + ".stats.jsonl")
    try:
        with open(path) as f:
            return sum(1 for _ in f)
    except OSError:
        return 0


def lastError(stderr):
    """sph_sim's message as it wrote it (its last non-empty lines)."""
    lines = [l for l in stderr.splitlines() if l.strip()]
    return "\n".join(lines[-3:]) if lines else "sph_sim failed without a message"


class SPHVDB_OT_export(bpy.types.Operator):
    """Write the scene file (and the mesh files) for sph_sim into the cache folder"""
    bl_idname = "sphvdb.export"
    bl_label = "Write scene file"

    def execute(self, context):
        try:
            path = export.writeScene(context, cacheFolder(context))
        except export.SetupError as e:
            self.report({"ERROR"}, f"sphvdb: {e}")
            return {"CANCELLED"}
        context.scene.sphvdb.status = f"wrote {path}"
        self.report({"INFO"}, f"sphvdb: wrote {path}")
        return {"FINISHED"}


class SPHVDB_OT_bake(bpy.types.Operator):
    """Simulate with sph_sim in the background (Esc cancels; Resume continues a cancelled bake)"""
    bl_idname = "sphvdb.bake"
    bl_label = "Bake"

    resume: bpy.props.BoolProperty(name="Resume", default=False,
                                   description="Continue the cache's last bake (sph_sim --resume)")
    wait: bpy.props.BoolProperty(name="Wait", default=False, options={"SKIP_SAVE"},
                                 description="Block until done (scripts and background mode)")

    _process = None
    _timer = None

    def start(self, context):
        settings = context.scene.sphvdb
        try:
            scene = export.writeScene(context, cacheFolder(context))
        except export.SetupError as e:
            self.report({"ERROR"}, f"sphvdb: {e}")
            return None
        command = [simProgram(context), scene, "-o", framesFolder(context), "-q",
                   "--resume" if self.resume else "--overwrite"]
        settings.status = "baking (Esc cancels)"
        print("sphvdb: " + " ".join(command))
        settings.progress = 0.0
        try:
            return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                    text=True)
        except OSError as e:
            self.report({"ERROR"}, f"sphvdb: cannot start {command[0]}: {e} (set the sph_sim "
                                   "path in the add-on's preferences)")
            return None

    def finish(self, context, process):
        out, err = process.communicate()
        settings = context.scene.sphvdb
        if process.returncode != 0:
            settings.status = "failed: " + lastError(err)
            self.report({"ERROR"}, lastError(err))
            return {"CANCELLED"}
        settings.progress = 100.0
        settings.status = f"baked {len(framePaths(context))} frames into {framesFolder(context)}"
        self.report({"INFO"}, "sphvdb: " + settings.status)
        return {"FINISHED"}

    def execute(self, context):
        process = self.start(context)
        if process is None:
            return {"CANCELLED"}
        if self.wait or bpy.app.background:
            return self.finish(context, process)
        self._process = process
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.5, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        wm = context.window_manager
        settings = context.scene.sphvdb
        if event.type == "ESC":
            self._process.terminate()
            self._process.wait()
            self.stop(context)
            settings.status = "cancelled; Resume continues from the last complete frame"
            self.report({"WARNING"}, "sphvdb: " + settings.status)
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        done = statsLines(context)
        settings.progress = 100.0 * done / max(settings.frames, 1)
        settings.status = f"baking: frame {done} of {settings.frames} (Esc cancels)"
        wm.progress_update(int(settings.progress))
        for area in context.screen.areas:
            area.tag_redraw()
        if self._process.poll() is None:
            return {"PASS_THROUGH"}
        self.stop(context)
        return self.finish(context, self._process)

    def stop(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()


class SPHVDB_OT_load(bpy.types.Operator):
    """Import the baked frames as a Volume object playing the sequence"""
    bl_idname = "sphvdb.load"
    bl_label = "Load"

    def execute(self, context):
        paths = framePaths(context)
        if not paths:
            self.report({"ERROR"}, f"sphvdb: no frames in {framesFolder(context)}; bake first")
            return {"CANCELLED"}
        removeLoaded(context)
        folder = os.path.dirname(paths[0]) + os.sep
        bpy.ops.object.volume_import(filepath=paths[0], directory=folder,
                                     files=[{"name": os.path.basename(p)} for p in paths],
                                     use_sequence_detection=True, align="WORLD",
                                     location=(0.0, 0.0, 0.0))
        obj = context.active_object
        obj.name = export.sceneName(context.scene.sphvdb) + "_fluid"
        obj["sphvdb_loaded"] = True
        # The frames are y-up: +90 degrees about X puts them where the objects are.
        obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
        volume = obj.data
        # sph_sim's frame N is the state at t = N / fps, Blender's frame start + N.
        volume.frame_start = context.scene.frame_start + 1
        volume.frame_offset = 0
        volume.sequence_mode = "CLIP"
        # Blender takes the grid named `vel` for motion blur; its velocities are m/s.
        volume.velocity_unit = "SECOND"
        if not volume.materials:
            volume.materials.append(waterMaterial())
        # The domain box and the initial fluid would hide the water: shown as outlines, not
        # rendered (obstacles stay as they are).
        for o in context.scene.objects:
            if o.sphvdb.role in ("DOMAIN", "FLUID"):
                o.display_type = "WIRE"
                o.hide_render = True
        context.scene.sphvdb.status = f"loaded {len(paths)} frames as {obj.name!r}"
        if context.scene.sphvdb.load_meshes:
            meshes = loadMeshes(self, context, paths)
            if meshes is None:
                return {"CANCELLED"}
            context.scene.sphvdb.status += f" and {meshes} meshes"
        self.report({"INFO"}, "sphvdb: " + context.scene.sphvdb.status)
        return {"FINISHED"}


def importPly(path):
    """Blender 4 replaced import_mesh.ply by wm.ply_import."""
    if "ply_import" in dir(bpy.ops.wm):
        bpy.ops.wm.ply_import(filepath=path)
    else:
        bpy.ops.import_mesh.ply(filepath=path)


def setInput(node, names, value):
    """The first of @a names that the node has (inputs were renamed in Blender 4)."""
    for name in names:
        if name in node.inputs:
            node.inputs[name].default_value = value
            return


def loadMeshes(op, context, paths):
    """sph_surface's meshes of the frames (made now if missing) as an animated mesh: one
    object a frame in the collection <name>_meshes, each shown (viewport and render) only at
    its own scene frame. Returns how many, or None after reporting an error."""
    from mathutils import Matrix

    settings = context.scene.sphvdb
    folder = meshesFolder(context)
    wanted = [os.path.join(folder, os.path.basename(p)[:-4] + ".ply") for p in paths]
    if not all(os.path.isfile(m) and os.path.getmtime(m) >= os.path.getmtime(p)
               for m, p in zip(wanted, paths)):
        command = [surfaceProgram(context), *paths, "-o", folder, "--format", "ply"]
        try:
            done = subprocess.run(command, capture_output=True, text=True)
        except OSError as e:
            op.report({"ERROR"}, f"sphvdb: cannot start {command[0]}: {e} (set the sph_surface "
                                 "path in the add-on's preferences)")
            return None
        if done.returncode != 0:
            settings.status = "meshing failed: " + lastError(done.stderr)
            op.report({"ERROR"}, lastError(done.stderr))
            return None
    collection = bpy.data.collections.new(export.sceneName(settings) + "_meshes")
    collection["sphvdb_loaded"] = True
    context.scene.collection.children.link(collection)
    material = waterMaterial(surface=True)
    zUp = Matrix.Rotation(math.pi / 2, 4, "X")
    start = context.scene.frame_start
    for n, path in enumerate(wanted, start=1):
        importPly(path)
        obj = context.active_object
        obj["sphvdb_loaded"] = True
        for owner in list(obj.users_collection):
            owner.objects.unlink(obj)
        collection.objects.link(obj)
        # The mesh itself turned z-up (an object hidden by its animation keeps the transform
        # the depsgraph last saw, docs/dcc.md).
        obj.data.transform(zUp)
        obj.data.materials.append(material)
        frame = start + n
        for f, hidden in ((frame - 1, True), (frame, False), (frame + 1, True)):
            obj.hide_viewport = obj.hide_render = hidden
            obj.keyframe_insert("hide_viewport", frame=f)
            obj.keyframe_insert("hide_render", frame=f)
    return len(wanted)


def waterMaterial(surface=False):
    """A Principled Volume reading the frames' `density` (rho / rho0, about 1 in the water),
    dense enough that water a few centimetres deep looks solid, tinted blue; or, for the
    meshes, a glass-like Principled BSDF."""
    name = "sphvdb_water_surface" if surface else "sphvdb_water"
    mat = bpy.data.materials.get(name)
    if mat is not None:
        return mat
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    if surface:
        nodes = mat.node_tree.nodes
        nodes.clear()
        out = nodes.new("ShaderNodeOutputMaterial")
        bsdf = nodes.new("ShaderNodeBsdfPrincipled")
        mat.node_tree.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
        setInput(bsdf, ["Base Color"], (0.8, 0.9, 1.0, 1.0))
        setInput(bsdf, ["Roughness"], 0.05)
        setInput(bsdf, ["Transmission", "Transmission Weight"], 1.0)
        setInput(bsdf, ["IOR"], 1.33)
        return mat
    nodes = mat.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    vol = nodes.new("ShaderNodeVolumePrincipled")
    vol.inputs["Color"].default_value = (0.35, 0.6, 0.9, 1.0)
    vol.inputs["Density"].default_value = 40.0
    vol.inputs["Density Attribute"].default_value = "density"
    mat.node_tree.links.new(vol.outputs["Volume"], out.inputs["Volume"])
    return mat


def removeLoaded(context):
    for collection in list(bpy.data.collections):
        if collection.get("sphvdb_loaded"):
            bpy.data.collections.remove(collection)
    for obj in list(bpy.data.objects):
        if obj.get("sphvdb_loaded"):
            data = obj.data
            bpy.data.objects.remove(obj, do_unlink=True)
            if isinstance(data, bpy.types.Volume) and data.users == 0:
                bpy.data.volumes.remove(data)
            elif isinstance(data, bpy.types.Mesh) and data.users == 0:
                bpy.data.meshes.remove(data)


class SPHVDB_OT_free(bpy.types.Operator):
    """Delete the baked frames and the loaded objects"""
    bl_idname = "sphvdb.free"
    bl_label = "Free"

    def execute(self, context):
        removeLoaded(context)
        shutil.rmtree(framesFolder(context), ignore_errors=True)
        shutil.rmtree(meshesFolder(context), ignore_errors=True)
        context.scene.sphvdb.progress = 0.0
        context.scene.sphvdb.status = "cache freed"
        return {"FINISHED"}


classes = (SPHVDB_OT_export, SPHVDB_OT_bake, SPHVDB_OT_load, SPHVDB_OT_free)
