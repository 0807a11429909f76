"""Pinocchio visual geometry as meshcat (three.js) geometry and materials.

Primitives become three.js shapes; meshes are drawn from the triangles
Pinocchio loaded (scale applied), so every format Pinocchio reads works and a
ghost copy can take a colour of its own.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from fjdsc.errors import ViewerError


def rgb_int(rgb) -> int:
    """A colour given as r, g, b in [0, 1] as the integer 0xRRGGBB three.js takes."""
    r, g, b = (round(255 * float(np.clip(c, 0.0, 1.0))) for c in rgb[:3])
    return (r << 16) + (g << 8) + b


def material(rgba, *, on_top: bool = False):
    """A Phong material of one colour; ``on_top`` draws it over everything (no depth test)."""
    import meshcat.geometry as mg

    extra = {"depthTest": False, "depthWrite": False} if on_top else {}
    opacity = float(rgba[3]) if len(rgba) > 3 else 1.0
    transparent = opacity < 1.0 or on_top  # transparent objects are drawn after the opaque ones
    return mg.MeshPhongMaterial(color=rgb_int(rgba), opacity=opacity, transparent=transparent, **extra)


def triangle_mesh(vertices: np.ndarray, faces: np.ndarray):
    """A meshcat BufferGeometry; 16-bit indices when they fit (halves the index bytes)."""
    import meshcat.geometry as mg
    import umsgpack

    class IndexedMesh(mg.Geometry):
        def lower(self, object_data):
            index = faces.astype(np.uint16 if vertices.shape[0] < 65536 else np.uint32)
            code, kind = (0x14, "Uint16Array") if index.dtype == np.uint16 else (0x16, "Uint32Array")
            return {
                "uuid": self.uuid,
                "type": "BufferGeometry",
                "data": {
                    "attributes": {"position": mg.pack_numpy_array(vertices.astype(np.float32).T)},
                    "index": {
                        "itemSize": 1,
                        "type": kind,
                        "array": umsgpack.Ext(code, index.tobytes()),
                        "normalized": False,
                    },
                },
            }

    return IndexedMesh()


def meshcat_geometry(obj: pin.GeometryObject) -> tuple[Any, np.ndarray]:
    """The meshcat geometry of one Pinocchio visual, and its fixed transform in the visual's frame.

    Meshes are taken from the triangles Pinocchio loaded (scale applied), so every
    format Pinocchio reads is drawn and a ghost can be given its own colour.

    Raises:
        ViewerError: a shape meshcat cannot draw, or a mesh without triangles.
    """
    import coal
    import meshcat.geometry as mg

    geom = obj.geometry
    T = np.eye(4)
    y_to_z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # three.js cylinders lie along y
    if isinstance(geom, coal.Box):
        return mg.Box([float(v) for v in 2.0 * np.asarray(geom.halfSide)]), T
    if isinstance(geom, coal.Sphere):
        return mg.Sphere(float(geom.radius)), T
    if isinstance(geom, coal.Ellipsoid):
        return mg.Ellipsoid([float(v) for v in geom.radii]), T
    if isinstance(geom, (coal.Cylinder, coal.Capsule)):  # a capsule is drawn as its cylinder
        return mg.Cylinder(2.0 * float(geom.halfLength), float(geom.radius)), y_to_z
    if isinstance(geom, coal.Cone):
        return mg.Cylinder(2.0 * float(geom.halfLength), radiusTop=0.0, radiusBottom=float(geom.radius)), y_to_z
    if isinstance(geom, coal.BVHModelBase):
        if geom.num_tris == 0:
            raise ViewerError(f"visual '{obj.name}': mesh '{obj.meshPath}' has no triangles")
        faces = np.empty((geom.num_tris, 3), dtype=np.int64)
        for k in range(geom.num_tris):
            tri = geom.tri_indices(k)
            faces[k] = (tri[0], tri[1], tri[2])
        return triangle_mesh(np.asarray(geom.vertices(), dtype=np.float32), faces), T
    raise ViewerError(f"visual '{obj.name}' is a {type(geom).__name__}, which the viewer cannot draw")


def box_corners(obj: pin.GeometryObject) -> np.ndarray:
    """The 8 corners of a visual's bounding box in its own frame [m], shape (8, 3)."""
    geom = obj.geometry
    geom.computeLocalAABB()
    lo, hi = np.asarray(geom.aabb_local.min_), np.asarray(geom.aabb_local.max_)
    return np.array([[(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
