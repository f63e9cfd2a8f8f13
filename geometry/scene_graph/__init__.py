"""Scene graphs as pure data (issue 15): named node paths, local and cached world transforms,
shared meshes (instancing), hierarchical bounds, frustum culling, ray picking and glTF 2.0 I/O.

Column vectors throughout: world(i) = world(parent(i)) @ local(i), a point maps as
world @ [x, y, z, 1]; quaternions are (x, y, z, w). The root node is "WORLD".
"""

from .bounds import bounding_spheres, node_boxes, subtree_boxes
from .culling import CullResult, cull, frustum_planes
from .examples import EXAMPLES, example
from .gltf import load_gltf, save_gltf
from .graph import DEFAULT_COLOR, ROOT, SceneGraph
from .raypick import Hit, camera_ray, ray_pick
from .transform import Transform, decompose

__all__ = ["DEFAULT_COLOR", "EXAMPLES", "ROOT", "CullResult", "Hit", "SceneGraph", "Transform",
           "bounding_spheres", "camera_ray", "cull", "decompose", "example", "frustum_planes",
           "load_gltf", "node_boxes", "ray_pick", "save_gltf", "subtree_boxes"]
