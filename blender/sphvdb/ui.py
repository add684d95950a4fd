"""The sphvdb panel in the Physics properties."""

import bpy


class SPHVDB_PT_physics(bpy.types.Panel):
    bl_label = "sphvdb"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "physics"

    @classmethod
    def poll(cls, context):
        return context.object is not None

    def draw(self, context):
        layout = self.layout
        obj = context.object
        layout.prop(obj.sphvdb, "role")
        role = obj.sphvdb.role
        if role == "INFLOW":
            layout.prop(obj.sphvdb, "inflow_radius")
            layout.prop(obj.sphvdb, "inflow_speed")
        if role != "DOMAIN":
            return
        settings = context.scene.sphvdb
        if 0.0 < settings.progress < 100.0:
            layout.prop(settings, "progress", slider=True)
        if settings.status:
            layout.label(text=settings.status)
        row = layout.row()
        row.operator("sphvdb.bake", text="Bake").resume = False
        row.operator("sphvdb.bake", text="Resume").resume = True
        row = layout.row()
        row.operator("sphvdb.load")
        row.operator("sphvdb.free")
        layout.prop(settings, "load_meshes", text="Load the surface meshes too")
        col = layout.column()
        for name in ("name", "spacing", "viscosity", "surface_tension", "density", "surface",
                     "frames", "cache_dir"):
            col.prop(settings, name)
        layout.operator("sphvdb.export")


classes = (SPHVDB_PT_physics,)
