"""sphvdb in Blender: mark objects as the domain, fluid, obstacles, inflows and outflows in
the Physics properties, then Bake (sph_sim runs in the background), Load (the frames as a
Volume object) and Free (the cache). docs/blender.md shows it step by step."""

bl_info = {
    "name": "sphvdb",
    "author": "sphvdb",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Physics > sphvdb",
    "description": "SPH fluid simulation with sph_sim: set up, bake and load VDB caches",
    "category": "Physics",
}

import bpy

from . import export, ops, ui


class SphvdbObjectSettings(bpy.types.PropertyGroup):
    role: bpy.props.EnumProperty(name="Role", items=export.ROLES, default="NONE")
    inflow_radius: bpy.props.FloatProperty(name="Radius", default=0.02, min=0.0, unit="LENGTH",
                                           description="Radius of the inflow's disc nozzle")
    inflow_speed: bpy.props.FloatProperty(name="Speed", default=1.0, min=0.001,
                                          unit="VELOCITY",
                                          description="Speed of the fluid leaving the nozzle")


class SphvdbSceneSettings(bpy.types.PropertyGroup):
    name: bpy.props.StringProperty(name="Name", default="sphvdb",
                                   description="Scene name: the stem of the cache's files")
    spacing: bpy.props.FloatProperty(name="Particle spacing", default=0.02, min=0.001,
                                     unit="LENGTH", precision=4,
                                     description="Resolution: the distance between particles")
    viscosity: bpy.props.FloatProperty(name="Viscosity", default=0.01, min=0.0,
                                       description="Dynamic viscosity, Pa s (water 0.001)")
    surface_tension: bpy.props.FloatProperty(name="Surface tension", default=0.0, min=0.0,
                                             description="Akinci 2013 coefficient; 0 is off")
    density: bpy.props.EnumProperty(
        name="Pressure", default="summation",
        items=[("summation", "WCSPH, summed density",
                "The seed's weakly compressible SPH: density summed over the neighbours"),
               ("continuity", "WCSPH, continuity density",
                "Density from the continuity equation with delta-SPH diffusion: calmer water "
                "at rest (docs/physics.md)")],
        description="The pressure solver's density (fluid.densityEquation); sphvdb's one "
                    "pressure solver is WCSPH")
    surface: bpy.props.EnumProperty(
        name="Surface", default="isotropic",
        items=[("isotropic", "Isotropic", "The SPH density: a sphere around every particle"),
               ("anisotropic", "Anisotropic",
                "Ellipsoids fitted to each particle's neighbours (Yu and Turk 2013): smoother "
                "surfaces; the meshes and the surface grid keep the water's volume, the density "
                "grid's iso surface lies about a particle spacing inside (docs/surfacing.md)")],
        description="Kernel of the cache's density and surface grids (output.surfaceKernel)")
    frames: bpy.props.IntProperty(name="Frames", default=48, min=1,
                                  description="Frames to simulate, from the scene's start")
    cache_dir: bpy.props.StringProperty(name="Cache", default="//sphvdb_cache", subtype="DIR_PATH",
                                        description="Folder of the scene file and the frames")
    load_meshes: bpy.props.BoolProperty(
        name="Meshes", default=False,
        description="Load also sph_surface's meshes of the frames (made when missing) as an "
                    "animated mesh")
    progress: bpy.props.FloatProperty(name="Progress", default=0.0, min=0.0, max=100.0,
                                      subtype="PERCENTAGE")
    status: bpy.props.StringProperty(name="Status", default="")


class SphvdbPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__
    sph_sim: bpy.props.StringProperty(
        name="sph_sim", subtype="FILE_PATH", default="",
        description="The sph_sim program (empty: $SPHVDB_SIM, then sph_sim on PATH)")

    sph_surface: bpy.props.StringProperty(
        name="sph_surface", subtype="FILE_PATH", default="",
        description="The sph_surface program for Load's meshes (empty: $SPHVDB_SURFACE, beside "
                    "sph_sim, then PATH)")

    def draw(self, context):
        self.layout.prop(self, "sph_sim")
        self.layout.prop(self, "sph_surface")


classes = (SphvdbObjectSettings, SphvdbSceneSettings, SphvdbPreferences) + ops.classes + ui.classes


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Object.sphvdb = bpy.props.PointerProperty(type=SphvdbObjectSettings)
    bpy.types.Scene.sphvdb = bpy.props.PointerProperty(type=SphvdbSceneSettings)


def unregister():
    del bpy.types.Scene.sphvdb
    del bpy.types.Object.sphvdb
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
