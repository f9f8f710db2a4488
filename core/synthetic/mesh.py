"""A labelled triangle mesh of a street scene, built from simple parts.

Every triangle carries the class code (docs/method.md section 2) and the object id of the
surface it belongs to, so a simulated laser hit inherits its ground truth from the
triangle it lands on.
"""
import numpy as np

__all__ = ["SceneMesh", "Frame"]


class Frame:
    """A 2-D placement: origin and unit 'forward' direction in the scene's xy plane.

    Local coordinates (u, v, w) map to ``origin + u * forward + v * left + w * up``.
    """

    def __init__(self, origin_xy, forward_xy):
        self.origin = np.asarray(origin_xy, dtype=np.float64)
        f = np.asarray(forward_xy, dtype=np.float64)
        self.forward = f / np.linalg.norm(f)
        self.left = np.array([-self.forward[1], self.forward[0]])

    def to_scene(self, u, v):
        """Scene xy of local (u, v); arrays broadcast, result shape (..., 2)."""
        u = np.asarray(u, dtype=np.float64)[..., None]
        v = np.asarray(v, dtype=np.float64)[..., None]
        return self.origin + u * self.forward + v * self.left

    def azimuth_deg(self):
        """Compass azimuth of 'forward' in the scene frame (0 = +y, 90 = +x)."""
        return float(np.degrees(np.arctan2(self.forward[0], self.forward[1])) % 360.0)


class SceneMesh:
    """Accumulates labelled triangles."""

    def __init__(self):
        self._vertices = []
        self._triangles = []
        self._labels = []
        self._objects = []
        self._n_vertices = 0

    # -- core ----------------------------------------------------------------------
    def add(self, vertices, triangles, label, object_id=-1):
        """Add a triangle soup; *vertices* (V, 3), *triangles* (T, 3) indices into it."""
        vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
        triangles = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
        labels = np.broadcast_to(np.asarray(label, dtype=np.int32), (len(triangles),))
        self._vertices.append(vertices)
        self._triangles.append(triangles + self._n_vertices)
        self._labels.append(np.array(labels))
        self._objects.append(np.full(len(triangles), object_id, dtype=np.int32))
        self._n_vertices += len(vertices)

    def arrays(self):
        """Return ``vertices (V,3) float64, triangles (T,3) int64, labels (T,), objects (T,)``."""
        return (np.concatenate(self._vertices), np.concatenate(self._triangles),
                np.concatenate(self._labels), np.concatenate(self._objects))

    # -- parts ---------------------------------------------------------------------
    def add_quad(self, corners, label, object_id=-1):
        """Add a planar quad from 4 corners given in order around it, shape (4, 3)."""
        self.add(corners, [[0, 1, 2], [0, 2, 3]], label, object_id)

    def add_heightfield(self, xy_of_uv, z_of_xy, u_range, v_range, step_m, label, object_id=-1):
        """Add a surface z = f(x, y) over a (u, v) rectangle.

        Parameters
        ----------
        xy_of_uv : callable (U, V) -> ndarray (..., 2)
            Maps rectangle coordinates to scene xy.
        z_of_xy : callable (X, Y) -> ndarray
            Height of the surface.
        u_range, v_range : (float, float)
        step_m : float
            Grid step; the surface is exact at grid nodes.
        """
        nu = max(1, int(np.ceil((u_range[1] - u_range[0]) / step_m)))
        nv = max(1, int(np.ceil((v_range[1] - v_range[0]) / step_m)))
        u, v = np.meshgrid(np.linspace(*u_range, nu + 1), np.linspace(*v_range, nv + 1), indexing="ij")
        xy = xy_of_uv(u, v)
        z = z_of_xy(xy[..., 0], xy[..., 1])
        vertices = np.column_stack([xy.reshape(-1, 2), np.asarray(z).reshape(-1)])
        idx = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
        a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
        c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        tris = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
        self.add(vertices, tris, label, object_id)

    def add_wall(self, bottom, top, label, object_id=-1):
        """Add a vertical (or any) strip between two polylines of equal length, (K, 3) each."""
        bottom = np.asarray(bottom, dtype=np.float64)
        top = np.asarray(top, dtype=np.float64)
        k = len(bottom)
        vertices = np.concatenate([bottom, top])
        i = np.arange(k - 1)
        tris = np.concatenate([np.column_stack([i, i + 1, k + i + 1]),
                               np.column_stack([i, k + i + 1, k + i])])
        self.add(vertices, tris, label, object_id)

    def add_box(self, frame, u_range, v_range, z_range, labels, object_id=-1):
        """Add an oriented box; *labels* maps face names to class codes.

        Face names: ``top``, ``bottom``, ``front`` (u = u_min, facing -forward), ``back``,
        ``right`` (v = v_min), ``left``. A face missing from *labels* is not built.
        """
        (u0, u1), (v0, v1), (z0, z1) = u_range, v_range, z_range
        c = {}
        for name, (u, v) in {"a": (u0, v0), "b": (u1, v0), "c": (u1, v1), "d": (u0, v1)}.items():
            xy = frame.to_scene(u, v)
            c[name + "0"] = [xy[0], xy[1], z0]
            c[name + "1"] = [xy[0], xy[1], z1]
        faces = {
            "top": ("a1", "b1", "c1", "d1"),
            "bottom": ("a0", "d0", "c0", "b0"),
            "front": ("a0", "a1", "d1", "d0"),
            "back": ("b0", "c0", "c1", "b1"),
            "right": ("a0", "b0", "b1", "a1"),
            "left": ("d0", "d1", "c1", "c0"),
        }
        for face, label in labels.items():
            self.add_quad([c[k] for k in faces[face]], label, object_id)

    def add_open3d(self, o3d_mesh, label, object_id=-1, translate=(0.0, 0.0, 0.0)):
        """Add an open3d TriangleMesh (cylinders, spheres), moved by *translate*."""
        vertices = np.asarray(o3d_mesh.vertices) + np.asarray(translate, dtype=np.float64)
        self.add(vertices, np.asarray(o3d_mesh.triangles), label, object_id)
