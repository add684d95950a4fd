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


def framePaths(context):
    stem = context.scene.sphvdb.name
    return sorted(glob.glob(os.path.join(glob.escape(framesFolder(context)), stem + "_[0-9][0-9][0-9][0-9].vdb")))


def statsLines(context):
    path = os.path.join(framesFolder(context), context.scene.sphvdb.name + ".stats.jsonl")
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
        settings.status = "baking: " + " ".join(command)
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
        settings.progress = 100.0 * statsLines(context) / max(settings.frames, 1)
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
        obj.name = context.scene.sphvdb.name + "_fluid"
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
        self.report({"INFO"}, "sphvdb: " + context.scene.sphvdb.status)
        return {"FINISHED"}


def waterMaterial():
    """A Principled Volume reading the frames' `density` (rho / rho0, about 1 in the water),
    dense enough that water a few centimetres deep looks solid, tinted blue."""
    mat = bpy.data.materials.get("sphvdb_water")
    if mat is not None:
        return mat
    mat = bpy.data.materials.new("sphvdb_water")
    mat.use_nodes = True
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
    for obj in list(bpy.data.objects):
        if obj.get("sphvdb_loaded"):
            data = obj.data
            bpy.data.objects.remove(obj, do_unlink=True)
            if isinstance(data, bpy.types.Volume) and data.users == 0:
                bpy.data.volumes.remove(data)


class SPHVDB_OT_free(bpy.types.Operator):
    """Delete the baked frames and the loaded objects"""
    bl_idname = "sphvdb.free"
    bl_label = "Free"

    def execute(self, context):
        removeLoaded(context)
        shutil.rmtree(framesFolder(context), ignore_errors=True)
        context.scene.sphvdb.progress = 0.0
        context.scene.sphvdb.status = "cache freed"
        return {"FINISHED"}


classes = (SPHVDB_OT_export, SPHVDB_OT_bake, SPHVDB_OT_load, SPHVDB_OT_free)
