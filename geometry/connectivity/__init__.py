"""The mesh core: every adjacency fact of a polygon mesh has its one owner here.

| fact | owner |
|---|---|
| corner next / prev / face (the flat layout's tables) | corners.py |
| the edge key, unique edges, face -> edge map, edge -> faces, face adjacency, boundary vertices | edges.py |
| connected components (vectorized union-find) | components.py |
| vertex one-rings (open, or closed with the vertex) and vertex -> faces, as CSR arrays | rings.py |
| half-edge twins, vertex fans, boundary loops | halfedge.py |
| consistent orientation (flip faces so neighbours agree, closed parts outward) | orientation.py |
| edge collapse with the link condition, batched (for simplification) | collapse.py |

Checks and statistics built on top (χ, genus, manifoldness, ...) are geometry/meshcheck.py.
Only the array-level modules are imported here; halfedge, orientation and collapse import
polymesh.py (which imports this package), so they are imported from their own modules.
"""

from .components import connected_components, root_labels
from .corners import corner_face, corner_next, corner_prev, tri_next, tri_prev
from .edges import (EdgeTable, boundary_vertex_mask, edge_counts, edge_keys, edge_table, face_adjacency, group_corners,
                    same_direction, sorted_side_keys, unique_edges)
from .rings import CSR, closed_rings, one_rings, vertex_faces

__all__ = [
    "CSR", "EdgeTable", "boundary_vertex_mask", "closed_rings", "connected_components", "corner_face", "corner_next",
    "corner_prev", "edge_counts", "edge_keys", "edge_table", "face_adjacency", "group_corners", "one_rings",
    "root_labels", "same_direction", "sorted_side_keys", "tri_next", "tri_prev", "unique_edges", "vertex_faces",
]
